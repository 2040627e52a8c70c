//! The few pieces of HTML the report is made of: escaped text, tables, definition lists.
//! Every string that comes from the user (case, section and component names, paths,
//! messages quoting them) goes through [`escape`]; only markup written here is not.

use std::fmt::Write as _;

/// `text` safe as HTML element content and as a quoted attribute value.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A table: a header row, then rows of cells (plain text, escaped when written).
pub struct Table {
    class: &'static str,
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    /// `class` sets the CSS of the table (`"data"`: numbers right-aligned).
    pub fn new(class: &'static str, header: &[&str]) -> Table {
        Table {
            class,
            header: header.iter().map(|h| h.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    pub fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }

    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    pub fn html(&self) -> String {
        let mut s = format!("<table class=\"{}\">\n<thead><tr>", self.class);
        for h in &self.header {
            let _ = write!(s, "<th>{}</th>", escape(h));
        }
        s.push_str("</tr></thead>\n<tbody>\n");
        for r in &self.rows {
            s.push_str("<tr>");
            for c in r {
                let _ = write!(s, "<td>{}</td>", escape(c));
            }
            s.push_str("</tr>\n");
        }
        s.push_str("</tbody>\n</table>\n");
        s
    }
}

/// A list of `term: value` pairs (plain text, escaped), as a two-column table that
/// prints well.
pub fn facts(pairs: &[(&str, String)]) -> String {
    let mut s = String::from("<table class=\"facts\">\n<tbody>\n");
    for (k, v) in pairs {
        let _ = writeln!(
            s,
            "<tr><th scope=\"row\">{}</th><td>{}</td></tr>",
            escape(k),
            escape(v)
        );
    }
    s.push_str("</tbody>\n</table>\n");
    s
}

/// A paragraph of plain text.
pub fn para(text: &str) -> String {
    format!("<p>{}</p>\n", escape(text))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup_in_user_text_is_inert() {
        assert_eq!(
            escape(r#"<script>alert("x")</script> & 'y'"#),
            "&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt; &amp; &#39;y&#39;"
        );
        let mut t = Table::new("data", &["name"]);
        t.row(vec!["<b>".into()]);
        assert!(t.html().contains("<td>&lt;b&gt;</td>"));
        assert!(
            facts(&[("a<", "b>".into())]).contains("<th scope=\"row\">a&lt;</th><td>b&gt;</td>")
        );
    }
}
