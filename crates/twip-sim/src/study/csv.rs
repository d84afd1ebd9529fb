//! The little CSV the studies need (RFC 4180 quoting): one record per line, fields quoted only
//! when they hold a comma, a quote or a line break. Error texts are written on one line, so every
//! record of a study file is exactly one line.

/// Appends `field` to `line`, quoted if needed.
pub fn push_field(line: &mut String, field: &str) {
    if field.contains([',', '"', '\n', '\r']) {
        line.push('"');
        line.push_str(&field.replace('"', "\"\""));
        line.push('"');
    } else {
        line.push_str(field);
    }
}

/// One CSV line (with its `\n`) from `fields`.
#[must_use]
pub fn line<S: AsRef<str>>(fields: &[S]) -> String {
    let mut out = String::new();
    for (j, f) in fields.iter().enumerate() {
        if j > 0 {
            out.push(',');
        }
        push_field(&mut out, f.as_ref());
    }
    out.push('\n');
    out
}

/// Replaces line breaks (and the whitespace around them) by single spaces.
#[must_use]
pub fn one_line(text: &str) -> String {
    text.split(['\n', '\r']).map(str::trim).filter(|s| !s.is_empty()).collect::<Vec<_>>().join(" ")
}

/// Parses CSV text into records. Errors give the 1-based line of the problem.
pub fn parse(text: &str) -> Result<Vec<Vec<String>>, (usize, String)> {
    let mut records = Vec::new();
    let mut record = Vec::new();
    let mut field = String::new();
    let mut quoted = false;
    let mut line = 1;
    let mut chars = text.chars().peekable();
    let mut at_field_start = true;
    while let Some(c) = chars.next() {
        if quoted {
            match c {
                '"' if chars.peek() == Some(&'"') => {
                    chars.next();
                    field.push('"');
                }
                '"' => {
                    quoted = false;
                    if !matches!(chars.peek(), None | Some(',' | '\n' | '\r')) {
                        return Err((line, "text after a closing quote".into()));
                    }
                }
                '\n' => {
                    line += 1;
                    field.push(c);
                }
                _ => field.push(c),
            }
            continue;
        }
        match c {
            '"' if at_field_start => {
                quoted = true;
                at_field_start = false;
            }
            '"' => return Err((line, "a quote inside an unquoted field".into())),
            ',' => {
                record.push(std::mem::take(&mut field));
                at_field_start = true;
            }
            '\r' => {}
            '\n' => {
                record.push(std::mem::take(&mut field));
                records.push(std::mem::take(&mut record));
                at_field_start = true;
                line += 1;
            }
            _ => {
                field.push(c);
                at_field_start = false;
            }
        }
    }
    if quoted {
        return Err((line, "unterminated quoted field".into()));
    }
    if !field.is_empty() || !record.is_empty() {
        record.push(field);
        records.push(record);
    }
    Ok(records)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting_round_trips() {
        let fields = ["1", "", "a,b", "say \"hi\"", "plain"];
        let text = line(&fields);
        assert_eq!(text, "1,,\"a,b\",\"say \"\"hi\"\"\",plain\n");
        assert_eq!(parse(&text).unwrap(), vec![fields.map(String::from).to_vec()]);
        assert_eq!(parse("a,b\n1,2").unwrap().len(), 2);
        assert!(parse("\"open").is_err());
        assert_eq!(one_line("first\n  second\r\nthird"), "first second third");
    }
}
