//! Reading the CSV the binary writes.

/// The fields of the first record of `csv`, read per RFC 4180 (quoted fields, doubled quotes;
/// a line break inside quotes belongs to the field).
pub fn first_record(csv: &str) -> Vec<String> {
    let (mut fields, mut field, mut quoted) = (Vec::new(), String::new(), false);
    let mut chars = csv.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => fields.push(std::mem::take(&mut field)),
            ('\n', false) => break,
            (c, _) => field.push(c),
        }
    }
    fields.push(field);
    fields
}
