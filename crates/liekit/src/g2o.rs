//! g2o pose-graph files (`VERTEX_SE2`, `EDGE_SE2`, `VERTEX_SE3:QUAT`,
//! `EDGE_SE3:QUAT`, `FIX`) scanned in one pass over the bytes: lines grouped
//! by their first field (the tag), the ids and numbers of the known tags
//! parsed, and the first bad line of each kind of problem remembered, so that
//! the caller (`liekit.solve.read_g2o`) reports problems in its own order.
//!
//! Syntax, that of Python's `str.splitlines` and `str.split` on ASCII text:
//! - a UTF-8 byte-order mark at the start is skipped;
//! - lines end at `\n`, `\r\n`, `\r`, `\v`, `\f`, `\x1c`, `\x1d` or `\x1e`
//!   (line numbers are 1-based and count every line);
//! - fields are separated by runs of spaces, tabs and `\x1f`;
//! - a line without fields, or whose first field starts with `#`, is skipped
//!   (a `#` elsewhere is an ordinary character);
//! - ids are `[+-]digits` fitting in `i64`, numbers are parsed by Rust's
//!   `str::parse::<f64>` (correctly rounded: the bits of Python's `float`);
//!   both also take Python's single underscores between digits (`1_000`).
//!
//! Not Python's: non-ASCII whitespace (U+00A0, U+2028, …) neither separates
//! fields nor ends lines, and non-ASCII digits are not digits.

use crate::text::{is_integer, parse_f64, parse_i64, token};
use std::collections::HashMap;

/// The fixed-width tags: `(tag, ids after the tag, numbers after the ids)`,
/// in the order of [`Scan::blocks`].
pub const TAGS: [(&str, usize, usize); 4] = [
    ("VERTEX_SE2", 1, 3),
    ("EDGE_SE2", 2, 9),
    ("VERTEX_SE3:QUAT", 1, 7),
    ("EDGE_SE3:QUAT", 2, 28),
];

/// What is wrong with a field of a line.
#[derive(Clone, Debug, PartialEq)]
pub enum FieldError {
    /// An id field that is not `[+-]digits`.
    NotAnInteger(String),
    /// An id that does not fit in `i64`.
    OutOfRange,
    /// A number field that does not parse.
    NotANumber(String),
    /// A number that is NaN or infinite (or overflows to ±∞).
    NonFinite,
}

/// A bad line: its 1-based number and what is wrong.
#[derive(Clone, Debug, PartialEq)]
pub struct LineError {
    /// 1-based line number.
    pub line: u64,
    /// What is wrong.
    pub kind: FieldError,
}

/// The lines of one fixed-width tag.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Block {
    /// The 1-based line number of each line, in file order.
    pub lines: Vec<u64>,
    /// `lines × nids` ids, row-major (0 where a field is missing or bad).
    pub ids: Vec<i64>,
    /// `lines × nvalues` numbers, row-major (0 where a field is missing or bad).
    pub values: Vec<f64>,
    /// The first line with the wrong number of fields: `(line, fields after
    /// the tag)`.
    pub field_count: Option<(u64, usize)>,
    /// The ids' problem: the first id (in file order) that is not an integer,
    /// else the first that is out of range.
    pub id_error: Option<LineError>,
    /// The numbers' problem: the first field (in file order) that is not a
    /// number, else the first line with a non-finite number.
    pub value_error: Option<LineError>,
}

/// The `FIX` lines: `FIX id [id …]`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Fix {
    /// The 1-based line number of each `FIX` line.
    pub lines: Vec<u64>,
    /// Every id of every line, flat, in file order.
    pub ids: Vec<i64>,
    /// The number of ids of each line.
    pub counts: Vec<u64>,
    /// The first `FIX` line without ids.
    pub empty: Option<u64>,
    /// As [`Block::id_error`].
    pub id_error: Option<LineError>,
}

/// A tag this module does not parse.
#[derive(Clone, Debug, PartialEq)]
pub struct Unknown {
    /// The tag (the first field of its lines).
    pub tag: String,
    /// How many lines carry it.
    pub count: u64,
    /// Its first line (1-based).
    pub first_line: u64,
}

/// A scanned file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scan {
    /// The lines of each tag of [`TAGS`], in that order.
    pub blocks: [Block; 4],
    /// The `FIX` lines.
    pub fix: Fix,
    /// The unknown tags in order of first appearance.
    pub unknown: Vec<Unknown>,
}

const FIELD: u8 = 0;
const BLANK: u8 = 1;
const BREAK: u8 = 2;

/// Byte classes: Python's ASCII whitespace, split into line breaks
/// (`str.splitlines`) and field separators (the rest of `str.split`'s).
static CLASS: [u8; 256] = {
    let mut c = [FIELD; 256];
    c[b' ' as usize] = BLANK;
    c[b'\t' as usize] = BLANK;
    c[0x1f] = BLANK;
    c[b'\n' as usize] = BREAK;
    c[b'\r' as usize] = BREAK;
    c[0x0b] = BREAK;
    c[0x0c] = BREAK;
    c[0x1c] = BREAK;
    c[0x1d] = BREAK;
    c[0x1e] = BREAK;
    c
};

/// The first problem of one kind: a bad field in file order beats a weak
/// problem (an overflowing id, a non-finite number) anywhere.
#[derive(Default)]
struct Firsts {
    bad: Option<LineError>,
    weak: Option<u64>,
}

impl Firsts {
    fn bad(&mut self, line: u64, kind: FieldError) {
        if self.bad.is_none() {
            self.bad = Some(LineError { line, kind });
        }
    }

    fn weak(&mut self, line: u64) {
        self.weak.get_or_insert(line);
    }

    fn finish(self, weak: FieldError) -> Option<LineError> {
        self.bad
            .or_else(|| self.weak.map(|line| LineError { line, kind: weak }))
    }
}

/// `s` without Python's digit-separating underscores (each `_` between two
/// ASCII digits), or `None` if it has none or one is misplaced.
fn without_underscores(s: &[u8]) -> Option<Vec<u8>> {
    if !s.contains(&b'_') {
        return None;
    }
    let digit = |k: Option<&u8>| k.is_some_and(u8::is_ascii_digit);
    let ok = s
        .iter()
        .enumerate()
        .all(|(k, &b)| b != b'_' || (k > 0 && digit(s.get(k - 1)) && digit(s.get(k + 1))));
    ok.then(|| s.iter().copied().filter(|&b| b != b'_').collect())
}

/// An id field, recording its problem.
fn id_field(f: &[u8], line: u64, err: &mut Firsts) -> i64 {
    if let Some(v) = parse_i64(f) {
        return v;
    }
    let plain = without_underscores(f);
    let s = plain.as_deref().unwrap_or(f);
    if let Some(v) = parse_i64(s) {
        return v;
    }
    if is_integer(s) {
        err.weak(line);
    } else {
        err.bad(line, FieldError::NotAnInteger(token(f)));
    }
    0
}

/// A number field, recording its problem.
fn value_field(f: &[u8], line: u64, err: &mut Firsts) -> f64 {
    // fields are cut at ASCII bytes of a buffer checked to be UTF-8
    let x = parse_f64(f, true).or_else(|| without_underscores(f).and_then(|s| parse_f64(&s, true)));
    match x {
        Some(x) if x.is_finite() => x,
        Some(_) => {
            err.weak(line);
            0.0
        }
        None => {
            err.bad(line, FieldError::NotANumber(token(f)));
            0.0
        }
    }
}

/// Reads the fields of the current line in place.
struct Cursor<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Cursor<'a> {
    /// The next field of the current line, or `None` at its end.
    #[inline]
    fn field(&mut self) -> Option<&'a [u8]> {
        let d = self.data;
        while self.pos < d.len() && CLASS[d[self.pos] as usize] == BLANK {
            self.pos += 1;
        }
        let start = self.pos;
        while self.pos < d.len() && CLASS[d[self.pos] as usize] == FIELD {
            self.pos += 1;
        }
        (self.pos > start).then(|| &d[start..self.pos])
    }

    /// Moves past the current line's break (`\r\n` is one).
    fn next_line(&mut self) {
        let d = self.data;
        while self.pos < d.len() && CLASS[d[self.pos] as usize] != BREAK {
            self.pos += 1;
        }
        if self.pos < d.len() {
            let crlf = d[self.pos] == b'\r' && d.get(self.pos + 1) == Some(&b'\n');
            self.pos += 1 + crlf as usize;
        }
    }
}

/// Scans a g2o file (see the module's doc for the syntax).
///
/// Returns every known tag's lines parsed, with the first problem of each
/// kind recorded rather than returned (a line with the wrong number of
/// fields, a bad id, a bad number), and the unknown tags counted.
///
/// # Errors
///
/// The error of `std::str::from_utf8` if `data` is not valid UTF-8.
pub fn scan(data: &[u8]) -> Result<Scan, std::str::Utf8Error> {
    std::str::from_utf8(data)?;
    let data = data.strip_prefix(b"\xef\xbb\xbf").unwrap_or(data);
    let mut out = Scan::default();
    let mut id_err: [Firsts; 5] = Default::default();
    let mut val_err: [Firsts; 4] = Default::default();
    let mut unknown: HashMap<&[u8], usize> = HashMap::new();
    let mut cur = Cursor { data, pos: 0 };
    let mut line = 0u64;
    while cur.pos < data.len() {
        line += 1;
        let Some(tag) = cur.field() else {
            cur.next_line();
            continue;
        };
        if tag[0] == b'#' {
            cur.next_line();
            continue;
        }
        if let Some(b) = TAGS.iter().position(|t| t.0.as_bytes() == tag) {
            let (_, nids, nvals) = TAGS[b];
            let block = &mut out.blocks[b];
            block.lines.push(line);
            let mut found = 0;
            while let Some(f) = cur.field() {
                if found < nids {
                    block.ids.push(id_field(f, line, &mut id_err[b]));
                } else if found < nids + nvals {
                    block.values.push(value_field(f, line, &mut val_err[b]));
                }
                found += 1;
            }
            if found != nids + nvals {
                let rows = block.lines.len();
                block.ids.resize(rows * nids, 0);
                block.values.resize(rows * nvals, 0.0);
                block.field_count.get_or_insert((line, found));
            }
        } else if tag == b"FIX" {
            let fix = &mut out.fix;
            fix.lines.push(line);
            let before = fix.ids.len();
            while let Some(f) = cur.field() {
                fix.ids.push(id_field(f, line, &mut id_err[4]));
            }
            let n = (fix.ids.len() - before) as u64;
            fix.counts.push(n);
            if n == 0 {
                fix.empty.get_or_insert(line);
            }
        } else {
            let k = *unknown.entry(tag).or_insert_with(|| {
                out.unknown.push(Unknown {
                    tag: token(tag),
                    count: 0,
                    first_line: line,
                });
                out.unknown.len() - 1
            });
            out.unknown[k].count += 1;
        }
        cur.next_line();
    }
    let [i0, i1, i2, i3, i4] = id_err;
    for (block, (ie, ve)) in out
        .blocks
        .iter_mut()
        .zip([i0, i1, i2, i3].into_iter().zip(val_err))
    {
        block.id_error = ie.finish(FieldError::OutOfRange);
        block.value_error = ve.finish(FieldError::NonFinite);
    }
    out.fix.id_error = i4.finish(FieldError::OutOfRange);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scan_str(s: &str) -> Scan {
        scan(s.as_bytes()).unwrap()
    }

    fn bad(line: u64, kind: FieldError) -> Option<LineError> {
        Some(LineError { line, kind })
    }

    #[test]
    fn lines_fields_comments_and_line_ends() {
        let s = "\u{feff}# c\r\nVERTEX_SE2 3 1 2 3\r\n\r\n \t\nVERTEX_SE2\t-4  1e5 .5 5.\rFIX 3 -4\n\
                 # VERTEX_SE2 1 2 3 4\x0bEDGE_SE2 3 -4 1 2 3 4 5 6 7 8 9\x0cFOO 1\x1cFOO\x1dBAR 2\n";
        let t = scan_str(s);
        let v = &t.blocks[0];
        assert_eq!(v.lines, [2, 5]);
        assert_eq!(v.ids, [3, -4]);
        assert_eq!(v.values, [1.0, 2.0, 3.0, 1e5, 0.5, 5.0]);
        assert_eq!(
            (v.field_count, v.id_error.clone(), v.value_error.clone()),
            (None, None, None)
        );
        let e = &t.blocks[1];
        assert_eq!(e.lines, [8]);
        assert_eq!(e.ids, [3, -4]);
        assert_eq!(e.values, (1..=9).map(f64::from).collect::<Vec<_>>());
        assert_eq!(t.fix.lines, [6]);
        assert_eq!(t.fix.ids, [3, -4]);
        assert_eq!(t.fix.counts, [2]);
        let names: Vec<_> = t
            .unknown
            .iter()
            .map(|u| (u.tag.as_str(), u.count, u.first_line))
            .collect();
        assert_eq!(names, [("FOO", 2, 9), ("BAR", 1, 11)]);
        assert!(t.blocks[2].lines.is_empty() && t.blocks[3].lines.is_empty());
        assert_eq!(scan_str(""), Scan::default());
    }

    #[test]
    fn a_hash_inside_a_line_is_a_field() {
        let t = scan_str("VERTEX_SE2 1 2 3 4 # no comment\n");
        assert_eq!(t.blocks[0].field_count, Some((1, 7)));
        let t = scan_str("VERTEX_SE2 1 2 3 #4\n");
        assert_eq!(
            t.blocks[0].value_error,
            bad(1, FieldError::NotANumber("#4".into()))
        );
    }

    #[test]
    fn the_first_problem_of_each_kind() {
        let s = "VERTEX_SE2 1 2 3 4\nVERTEX_SE2 1 2 3\nVERTEX_SE2 1 2 3 4 5\n";
        assert_eq!(scan_str(s).blocks[0].field_count, Some((2, 3)));
        // a non-integer anywhere beats an earlier overflow
        let s = "VERTEX_SE2 9223372036854775808 0 0 0\nVERTEX_SE2 1.5 0 0 0\nVERTEX_SE2 x 0 0 0\n";
        assert_eq!(
            scan_str(s).blocks[0].id_error,
            bad(2, FieldError::NotAnInteger("1.5".into()))
        );
        let s = "VERTEX_SE2 1 0 0 0\nVERTEX_SE2 -9223372036854775809 0 0 0\n";
        assert_eq!(
            scan_str(s).blocks[0].id_error,
            bad(2, FieldError::OutOfRange)
        );
        // a non-number anywhere beats an earlier non-finite number
        let s = "EDGE_SE2 1 2 inf 0 0 1 0 0 1 0 1\nEDGE_SE2 1 2 0 0 0 1 0 0 1 0 abc\n";
        let e = &scan_str(s).blocks[1];
        assert_eq!(e.value_error, bad(2, FieldError::NotANumber("abc".into())));
        assert_eq!(e.id_error, None);
        for x in ["nan", "-inf", "Infinity", "1e400"] {
            let s = format!("VERTEX_SE2 1 0 0 0\nVERTEX_SE2 2 0 {x} 0\n");
            assert_eq!(
                scan_str(&s).blocks[0].value_error,
                bad(2, FieldError::NonFinite),
                "{x}"
            );
        }
        let t = scan_str("FIX\nFIX 1 x\nFIX 99999999999999999999\n");
        assert_eq!(t.fix.empty, Some(1));
        assert_eq!(t.fix.counts, [0, 2, 1]);
        assert_eq!(t.fix.id_error, bad(2, FieldError::NotAnInteger("x".into())));
    }

    #[test]
    fn rows_stay_rectangular_on_bad_counts() {
        let t = scan_str("EDGE_SE2 1\nEDGE_SE2 1 2 1 2 3 4 5 6 7 8 9 10 11\n");
        let e = &t.blocks[1];
        assert_eq!((e.ids.len(), e.values.len()), (4, 18));
        assert_eq!(e.field_count, Some((1, 1)));
    }

    #[test]
    fn numbers_are_correctly_rounded_and_take_python_underscores() {
        let t = scan_str("VERTEX_SE2 1_0 1_000.5 2e1_0 9007199254740993\n");
        let v = &t.blocks[0];
        assert_eq!(v.ids, [10]);
        assert_eq!(v.values, [1000.5, 2e10, 9007199254740992.0]);
        for tok in ["1__0", "_1", "1_", "1_.5", "1._5", "1_e5"] {
            let s = format!("VERTEX_SE2 1 {tok} 0 0\n");
            assert_eq!(
                scan_str(&s).blocks[0].value_error,
                bad(1, FieldError::NotANumber(tok.into())),
                "{tok}"
            );
            let s = format!("VERTEX_SE2 {tok} 0 0 0\n");
            assert_eq!(
                scan_str(&s).blocks[0].id_error,
                bad(1, FieldError::NotAnInteger(tok.into())),
                "{tok}"
            );
        }
        assert_eq!(scan_str("FIX +7 -0 0012\n").fix.ids, [7, 0, 12]);
    }

    #[test]
    fn invalid_utf8_is_an_error() {
        assert!(scan(b"VERTEX_SE2 1 0 0 0\n\xff\n").is_err());
        assert!(scan("# é\nVERTEX_SE2 1 0 0 0\n".as_bytes()).is_ok());
    }
}
