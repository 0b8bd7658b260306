//! `--set key.path=value`: edits a RON document as a tree, keeping struct and enum-variant
//! names (which a generic `ron::Value` would lose), then prints it back for serde.
//!
//! `--set loading.pressure_mpa=0.3` replaces (or inserts) one field;
//! `--set 'surface=Sine(wavelength_um: 100.0, amplitude_um: 0.5)'` replaces a whole value;
//! a missing parent is created as an anonymous struct (`mesh: (contact_size_um: 0.5)`).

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

/// A RON value as a tree.
#[derive(Debug, Clone, PartialEq)]
pub enum Node {
    /// `Name(field: v, …)` or `(field: v, …)`.
    Struct(Option<String>, Vec<(String, Node)>),
    /// `Name(v, …)` or `(v, …)`.
    Tuple(Option<String>, Vec<Node>),
    /// `[v, …]`.
    List(Vec<Node>),
    /// `{k: v, …}`.
    Map(Vec<(Node, Node)>),
    /// A number, string, char, bool or unit identifier, as written.
    Atom(String),
}

/// A parsed document: leading attributes (`#![enable(..)]`) and the root value.
#[derive(Debug, Clone, PartialEq)]
pub struct Document {
    attributes: Vec<String>,
    root: Node,
}

struct Parser<'a> {
    text: &'a str,
    pos: usize,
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
                Ok(Node::List(items))
            }
            Some('{') => {
                self.pos += 1;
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

/// Parses one RON value (with optional leading `#![…]` attributes).
fn parse_document(text: &str) -> Result<Document, SyntaxError> {
    let mut p = Parser { text, pos: 0 };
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
    Ok(Document { attributes, root })
}

fn write(node: &Node, out: &mut String) {
    let name = |n: &Option<String>, out: &mut String| {
        if let Some(n) = n {
            out.push_str(n);
        }
    };
    match node {
        Node::Struct(n, fields) => {
            name(n, out);
            out.push('(');
            for (i, (f, v)) in fields.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                out.push_str(f);
                out.push_str(": ");
                write(v, out);
            }
            out.push(')');
        }
        Node::Tuple(n, items) => {
            name(n, out);
            out.push('(');
            for (i, v) in items.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                write(v, out);
            }
            out.push(')');
        }
        Node::List(items) => {
            out.push('[');
            for (i, v) in items.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                write(v, out);
            }
            out.push(']');
        }
        Node::Map(entries) => {
            out.push('{');
            for (i, (k, v)) in entries.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                write(k, out);
                out.push_str(": ");
                write(v, out);
            }
            out.push('}');
        }
        Node::Atom(a) => out.push_str(a),
    }
}

impl Document {
    /// Parses a RON document.
    pub fn parse(text: &str) -> Result<Self, SyntaxError> {
        parse_document(text)
    }

    /// The document as RON text.
    pub fn to_ron(&self) -> String {
        let mut out = self.attributes.join("\n");
        if !out.is_empty() {
            out.push('\n');
        }
        write(&self.root, &mut out);
        out
    }

    /// Applies `key.path=value`.
    pub fn apply(&mut self, assignment: &str) -> Result<(), String> {
        let (path, value) = assignment
            .split_once('=')
            .ok_or_else(|| format!("'{assignment}': expected key.path=value, e.g. loading.pressure_mpa=0.3"))?;
        let keys: Vec<&str> = path.trim().split('.').map(str::trim).collect();
        if keys
            .iter()
            .any(|k| k.is_empty() || !k.chars().all(|c| c.is_alphanumeric() || c == '_'))
        {
            return Err(format!(
                "'{path}': a key path is field names joined by '.', e.g. mesh.contact_size_um"
            ));
        }
        let value = parse_document(value.trim())
            .map_err(|e| {
                format!(
                    "'{assignment}': the value is not valid RON ({} at column {})",
                    e.message, e.column
                )
            })?
            .root;
        let mut node = &mut self.root;
        for (depth, key) in keys.iter().enumerate() {
            let Node::Struct(_, fields) = node else {
                return Err(format!(
                    "'{path}': '{}' is not a struct with named fields",
                    keys[..depth].join(".")
                ));
            };
            let idx = match fields.iter().position(|(f, _)| f == key) {
                Some(i) => i,
                None => {
                    fields.push((key.to_string(), Node::Struct(None, Vec::new())));
                    fields.len() - 1
                }
            };
            node = &mut fields[idx].1;
        }
        *node = value;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENE: &str = "// comment\nScene(\n  surface: Sine(wavelength_um: 100.0, amplitude_um: 4.0), /* c */\n  material: Elastic(youngs_mpa: 10.0, poisson: 0.4995),\n  loading: (pressure_mpa: 1.0),\n  list: [(a: 1, b: \"x,)\"), (a: 2, b: 'c')],\n  t: Some(3),\n)";

    #[test]
    fn overrides_work() {
        let mut d = Document::parse(SCENE).unwrap();
        d.apply("loading.pressure_mpa=0.3").unwrap();
        d.apply("surface=Sine(wavelength_um: 100.0, amplitude_um: 0.5)")
            .unwrap();
        d.apply("mesh.contact_size_um = 0.5").unwrap();
        d.apply("contact=Penalty(factor: 10.0)").unwrap();
        d.apply("contact.factor=20.0").unwrap();
        let text = d.to_ron();
        assert!(text.contains("pressure_mpa: 0.3"), "{text}");
        assert!(text.contains("amplitude_um: 0.5"));
        assert!(text.contains("mesh: (contact_size_um: 0.5)"));
        assert!(text.contains("contact: Penalty(factor: 20.0)"));
        assert!(text.contains("b: \"x,)\""));
        assert!(text.contains("t: Some(3)"));
        // Round trip.
        assert_eq!(Document::parse(&text).unwrap(), d);
    }

    #[test]
    fn overrides_handle_errors() {
        let mut d = Document::parse(SCENE).unwrap();
        assert!(d.apply("loading.pressure_mpa").is_err());
        assert!(d.apply("surface.wavelength_um.x=1").is_err());
        assert!(d.apply("loading.pressure_mpa=(").is_err());
        assert!(d.apply("=3").is_err());
        let e = Document::parse("Scene(\n  a: 1,\n  b: (c: 2\n)").unwrap_err();
        assert_eq!(e.line, 4);
        assert!(Document::parse("Scene(a: 1) trailing").is_err());
    }
}
