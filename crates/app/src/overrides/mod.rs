//! `--set key.path=value`: edits a RON document as a tree, keeping struct and enum-variant
//! names (which a generic `ron::Value` would lose), then prints it back for serde.
//!
//! `--set loading.pressure_mpa=0.3` replaces (or inserts) one field;
//! `--set 'surface=Sine(wavelength_um: 100.0, amplitude_um: 0.5)'` replaces a whole value;
//! a missing parent is created as an anonymous struct (`mesh: (contact_size_um: 0.5)`).

mod parser;

pub use parser::{SyntaxError, MAX_DEPTH};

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

fn write(node: &Node, out: &mut String) {
    match node {
        Node::Struct(n, fields) => {
            out.push_str(n.as_deref().unwrap_or(""));
            separated(fields, ('(', ')'), out, |(f, v), out| {
                out.push_str(f);
                out.push_str(": ");
                write(v, out);
            });
        }
        Node::Tuple(n, items) => {
            out.push_str(n.as_deref().unwrap_or(""));
            separated(items, ('(', ')'), out, write);
        }
        Node::List(items) => separated(items, ('[', ']'), out, write),
        Node::Map(entries) => separated(entries, ('{', '}'), out, |(k, v), out| {
            write(k, out);
            out.push_str(": ");
            write(v, out);
        }),
        Node::Atom(a) => out.push_str(a),
    }
}

/// `items` written by `item`, comma separated, between the `brackets`.
fn separated<T>(items: &[T], brackets: (char, char), out: &mut String, mut item: impl FnMut(&T, &mut String)) {
    out.push(brackets.0);
    for (i, v) in items.iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        item(v, out);
    }
    out.push(brackets.1);
}

impl Document {
    /// Parses a RON document.
    pub fn parse(text: &str) -> Result<Self, SyntaxError> {
        let (attributes, root) = parser::parse(text)?;
        Ok(Self { attributes, root })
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

    /// Whether the document gives `key.path` (a field of named-field structs from the root
    /// down, e.g. `numerics.relative_tolerance`).
    pub fn contains(&self, path: &str) -> bool {
        let mut node = &self.root;
        for key in path.split('.') {
            let Node::Struct(_, fields) = node else {
                return false;
            };
            match fields.iter().find(|(f, _)| f == key) {
                Some((_, v)) => node = v,
                None => return false,
            }
        }
        true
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
        if keys.len() > MAX_DEPTH {
            return Err(format!("'{path}': a key path is at most {MAX_DEPTH} fields deep"));
        }
        let value = parser::parse(value.trim())
            .map_err(|e| {
                format!(
                    "'{assignment}': the value is not valid RON ({} at column {})",
                    e.message, e.column
                )
            })?
            .1;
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

    #[test]
    fn contains_finds_given_keys_only() {
        let mut d = Document::parse(SCENE).unwrap();
        assert!(d.contains("loading.pressure_mpa"));
        assert!(d.contains("surface"));
        assert!(d.contains("surface.wavelength_um"), "a named enum variant's field");
        assert!(!d.contains("loading.speed_mm_s"));
        assert!(!d.contains("mesh.contact_size_um"));
        assert!(!d.contains("t.x"), "Some(3) has no fields");
        d.apply("mesh.contact_size_um=0.5").unwrap();
        assert!(d.contains("mesh.contact_size_um"));
    }

    /// 20 000 nested brackets give a syntax error at the 65th, not a stack overflow; 64 parse.
    #[test]
    fn nesting_is_limited() {
        for open in ["(", "[", "{", "Some("] {
            let text = format!("{}1{}", open.repeat(20_000), ")".repeat(20_000));
            let e = Document::parse(&text).unwrap_err();
            assert_eq!(e.message, format!("nested deeper than {MAX_DEPTH} levels"), "{open}");
            assert_eq!((e.line, e.column), (1, (MAX_DEPTH + 1) * open.len()), "{open}");
        }
        let text = format!("Scene(\n  a: {}1{})", "(".repeat(20_000), ")".repeat(20_000));
        let e = Document::parse(&text).unwrap_err();
        assert_eq!((e.line, e.column), (2, 6 + MAX_DEPTH - 1), "{e:?}");
        let ok = format!("{}1{}", "(".repeat(MAX_DEPTH), ")".repeat(MAX_DEPTH));
        assert_eq!(Document::parse(&ok).unwrap().to_ron(), ok);
        let mut d = Document::parse(SCENE).unwrap();
        let e = d.apply(&format!("surface={}1{}", "(".repeat(20_000), ")".repeat(20_000)));
        assert!(e.unwrap_err().contains("nested deeper than 64 levels"));
        let long_path = vec!["a"; 20_000].join(".");
        assert!(d
            .apply(&format!("{long_path}=1"))
            .unwrap_err()
            .contains("at most 64 fields"));
    }
}
