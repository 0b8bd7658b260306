//! The RON reader of the `--set` patcher: a small recursive-descent parser into [`Node`]
//! trees that keeps struct and enum-variant names, comments dropped. Brackets may nest at most
//! [`MAX_DEPTH`] deep.

use super::Node;

/// Deepest bracket nesting accepted (scenes nest a few levels; the limit keeps a pathological
/// input from overflowing the stack of the recursive descent).
pub const MAX_DEPTH: usize = 64;

/// A syntax error with its 1-based line and column.
#[derive(Debug, Clone, PartialEq)]
pub struct SyntaxError {
    /// Line.
    pub line: usize,
    /// Column.
    pub column: usize,
    /// What was expected.
    pub message: String,
}

struct Parser<'a> {
    text: &'a str,
    pos: usize,
    /// Brackets open at `pos`.
    depth: usize,
}

impl<'a> Parser<'a> {
    fn error(&self, message: impl Into<String>) -> SyntaxError {
        let before = &self.text[..self.pos.min(self.text.len())];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        SyntaxError {
            line,
            column,
            message: message.into(),
        }
    }

    /// Counts a bracket just opened; past [`MAX_DEPTH`] a syntax error at it (so that a
    /// pathological input cannot overflow the stack).
    fn open(&mut self) -> Result<(), SyntaxError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            self.pos -= 1;
            return Err(self.error(format!("nested deeper than {MAX_DEPTH} levels")));
        }
        Ok(())
    }

    fn peek(&self) -> Option<char> {
        self.text[self.pos..].chars().next()
    }

    fn skip(&mut self) {
        loop {
            let rest = &self.text[self.pos..];
            let trimmed = rest.trim_start();
            self.pos += rest.len() - trimmed.len();
            if trimmed.starts_with("//") {
                self.pos += trimmed.find('\n').unwrap_or(trimmed.len());
            } else if trimmed.starts_with("/*") {
                self.pos += trimmed.find("*/").map_or(trimmed.len(), |e| e + 2);
            } else {
                break;
            }
        }
    }

    fn eat(&mut self, c: char) -> bool {
        self.skip();
        if self.peek() == Some(c) {
            self.pos += c.len_utf8();
            true
        } else {
            false
        }
    }

    fn ident(&mut self) -> Option<String> {
        self.skip();
        let rest = &self.text[self.pos..];
        let len = rest
            .find(|c: char| !(c.is_alphanumeric() || c == '_'))
            .unwrap_or(rest.len());
        if len == 0 || rest.starts_with(|c: char| c.is_ascii_digit()) {
            return None;
        }
        self.pos += len;
        Some(rest[..len].to_string())
    }

    fn atom(&mut self) -> Result<Node, SyntaxError> {
        self.skip();
        let rest = &self.text[self.pos..];
        let quote = rest.chars().next();
        let len = if quote == Some('"') || quote == Some('\'') {
            let q = quote.unwrap_or('"');
            let mut escaped = false;
            let mut end = None;
            for (i, c) in rest.char_indices().skip(1) {
                if escaped {
                    escaped = false;
                } else if c == '\\' {
                    escaped = true;
                } else if c == q {
                    end = Some(i + 1);
                    break;
                }
            }
            end.ok_or_else(|| self.error("unterminated string"))?
        } else {
            rest.find(|c: char| c.is_whitespace() || ",)]}:".contains(c))
                .unwrap_or(rest.len())
        };
        if len == 0 {
            return Err(self.error("expected a value"));
        }
        self.pos += len;
        Ok(Node::Atom(rest[..len].to_string()))
    }

    /// `(…)` contents after the opening parenthesis.
    fn parenthesised(&mut self, name: Option<String>) -> Result<Node, SyntaxError> {
        self.open()?;
        let mut fields = Vec::new();
        let mut items = Vec::new();
        loop {
            if self.eat(')') {
                break;
            }
            let save = self.pos;
            let field = self.ident().filter(|_| self.eat(':'));
            match field {
                Some(f) => fields.push((f, self.value()?)),
                None => {
                    self.pos = save;
                    items.push(self.value()?);
                }
            }
            if !self.eat(',') {
                if !self.eat(')') {
                    return Err(self.error("expected ',' or ')'"));
                }
                break;
            }
        }
        self.depth -= 1;
        match (fields.is_empty(), items.is_empty()) {
            (_, true) => Ok(Node::Struct(name, fields)),
            (true, false) => Ok(Node::Tuple(name, items)),
            _ => Err(self.error("mixed named and unnamed entries in (…)")),
        }
    }

    fn value(&mut self) -> Result<Node, SyntaxError> {
        self.skip();
        match self.peek() {
            Some('(') => {
                self.pos += 1;
                self.parenthesised(None)
            }
            Some('[') => {
                self.pos += 1;
                self.open()?;
                let mut items = Vec::new();
                loop {
                    if self.eat(']') {
                        break;
                    }
                    items.push(self.value()?);
                    if !self.eat(',') {
                        if !self.eat(']') {
                            return Err(self.error("expected ',' or ']'"));
                        }
                        break;
                    }
                }
                self.depth -= 1;
                Ok(Node::List(items))
            }
            Some('{') => {
                self.pos += 1;
                self.open()?;
                let mut entries = Vec::new();
                loop {
                    if self.eat('}') {
                        break;
                    }
                    let k = self.value()?;
                    if !self.eat(':') {
                        return Err(self.error("expected ':' in a map"));
                    }
                    entries.push((k, self.value()?));
                    if !self.eat(',') {
                        if !self.eat('}') {
                            return Err(self.error("expected ',' or '}'"));
                        }
                        break;
                    }
                }
                self.depth -= 1;
                Ok(Node::Map(entries))
            }
            Some(c) if c.is_alphabetic() || c == '_' => {
                let name = self.ident().ok_or_else(|| self.error("expected an identifier"))?;
                if self.eat('(') {
                    self.parenthesised(Some(name))
                } else {
                    Ok(Node::Atom(name))
                }
            }
            Some(_) => self.atom(),
            None => Err(self.error("unexpected end of input")),
        }
    }
}

/// Parses one RON value (with optional leading `#![…]` attributes): the attributes as written
/// and the value's tree.
pub(super) fn parse(text: &str) -> Result<(Vec<String>, Node), SyntaxError> {
    let mut p = Parser { text, pos: 0, depth: 0 };
    let mut attributes = Vec::new();
    loop {
        p.skip();
        if p.text[p.pos..].starts_with("#!") {
            let end = p.text[p.pos..]
                .find(']')
                .ok_or_else(|| p.error("unterminated attribute"))?;
            attributes.push(p.text[p.pos..p.pos + end + 1].to_string());
            p.pos += end + 1;
        } else {
            break;
        }
    }
    let root = p.value()?;
    p.skip();
    if p.pos < text.len() {
        return Err(p.error("unexpected text after the value"));
    }
    Ok((attributes, root))
}
