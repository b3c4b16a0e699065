//! Numeric text tables: a byte buffer of lines → a row-major `f64` table with
//! a fixed number of fields a line (the trajectory readers' TUM, KITTI and
//! EuRoC files).
//!
//! Syntax, what NumPy's `loadtxt(comments="#")` accepts:
//! - lines end at `\n`, `\r\n` or a lone `\r`; a UTF-8 byte-order mark at the
//!   start is skipped;
//! - `#` starts a comment running to the end of its line; lines that are blank
//!   once the comment is removed are skipped (they are not rows but they are
//!   counted in line numbers);
//! - fields are separated by runs of spaces, tabs, vertical tabs or form feeds,
//!   or, with [`Options::commas`], by single commas (an empty field is then an
//!   error), the blanks around each field removed;
//! - every number is parsed by Rust's `str::parse::<f64>`, which is correctly
//!   rounded (Clinger's and Eisel–Lemire's algorithms): the same bits as
//!   Python's `float` and NumPy's parser for every decimal string; `inf` and
//!   `nan` parse but are rejected as non-finite, as is an overflow to ±∞.
//!
//! The first bad line (1-based) is reported, with what is wrong with it:
//! [`ErrorKind`].

/// What the parser is told about the table.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// Fields kept a row (the table's width).
    pub ncols: usize,
    /// Fields are separated by commas (otherwise by runs of blanks).
    pub commas: bool,
    /// Lines may have more than `ncols` fields; the extra ones are ignored
    /// (not parsed).
    pub at_least: bool,
    /// The first field is an integer (`[+-]digits`, fitting in `i64`), kept
    /// exactly in [`Table::ints`]; its column in [`Table::values`] is 0.
    pub int_first: bool,
}

/// A parsed table.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// `rows × ncols` numbers, row-major.
    pub values: Vec<f64>,
    /// The 1-based line number of each row.
    pub lines: Vec<u64>,
    /// With [`Options::int_first`], the first field of each row; else empty.
    pub ints: Vec<i64>,
}

/// What is wrong with a line.
#[derive(Clone, Debug, PartialEq)]
pub enum ErrorKind {
    /// The line has `found` fields (not `ncols`, or fewer with `at_least`).
    FieldCount {
        /// The number of fields on the line.
        found: usize,
    },
    /// A field is not a number.
    NotANumber(String),
    /// The first field is not an integer (with [`Options::int_first`]).
    NotAnInteger(String),
    /// A number is NaN or infinite.
    NonFinite,
}

/// The first bad line of a buffer.
#[derive(Clone, Debug, PartialEq)]
pub struct ParseError {
    /// 1-based line number.
    pub line: u64,
    /// What is wrong.
    pub kind: ErrorKind,
}

/// Byte classes: what ends a field.
const FIELD: u8 = 0;
const BLANK: u8 = 1;
/// `\n`, `\r` or `#`: the end of a line's fields.
const END: u8 = 2;
const COMMA: u8 = 3;

static CLASS: [u8; 256] = {
    let mut c = [FIELD; 256];
    c[b' ' as usize] = BLANK;
    c[b'\t' as usize] = BLANK;
    c[0x0b] = BLANK;
    c[0x0c] = BLANK;
    c[b'\n' as usize] = END;
    c[b'\r' as usize] = END;
    c[b'#' as usize] = END;
    c[b',' as usize] = COMMA;
    c
};

#[inline]
fn is_blank(b: u8) -> bool {
    CLASS[b as usize] == BLANK
}

fn trim(mut s: &[u8]) -> &[u8] {
    while let [b, rest @ ..] = s {
        if !is_blank(*b) {
            break;
        }
        s = rest;
    }
    while let [rest @ .., b] = s {
        if !is_blank(*b) {
            break;
        }
        s = rest;
    }
    s
}

/// A field as a `String` (lossy: fields are cut at ASCII bytes of valid
/// UTF-8 in practice), for error messages.
pub(crate) fn token(s: &[u8]) -> String {
    String::from_utf8_lossy(s).into_owned()
}

/// A field as `f64` (`None` if it is not a number). With `utf8` the field is
/// known to be valid UTF-8 (cut at ASCII bytes of a valid buffer).
pub(crate) fn parse_f64(s: &[u8], utf8: bool) -> Option<f64> {
    if utf8 {
        // SAFETY: the chunk is valid UTF-8 and fields are cut at ASCII bytes
        // (blanks, commas, line ends, `#`), never inside a character.
        return unsafe { std::str::from_utf8_unchecked(s) }
            .parse::<f64>()
            .ok();
    }
    // Rust's grammar is Python's `float` minus underscores and blanks
    // (trimmed already): `[+-]` digits `[.digits]` `[e[+-]digits]`, `inf`,
    // `infinity`, `nan` (any case)
    std::str::from_utf8(s).ok()?.parse::<f64>().ok()
}

/// Whether a field is an integer's text, `[+-]digits` (of any size).
pub(crate) fn is_integer(s: &[u8]) -> bool {
    let digits = match s {
        [b'+' | b'-', rest @ ..] => rest,
        _ => s,
    };
    !digits.is_empty() && digits.iter().all(u8::is_ascii_digit)
}

/// A field as `i64`: `[+-]digits` fitting in `i64`, else `None` (see
/// [`is_integer`] to tell a non-integer from an overflow).
pub(crate) fn parse_i64(s: &[u8]) -> Option<i64> {
    if !is_integer(s) {
        return None;
    }
    // `i64::from_str` takes an optional sign and digits, and rejects overflow
    std::str::from_utf8(s).ok()?.parse::<i64>().ok()
}

#[inline]
fn ends_line(b: u8) -> bool {
    CLASS[b as usize] == END
}

/// The end of the blank-separated field at `pos`: the first blank, line end
/// or `#` from it. Eight bytes at a time: each of those bytes is below `0x21`
/// or is `#`, and the lowest byte flagged by the two zero-byte tests is the
/// first such (others below `0x21`, control characters, are passed over).
#[inline]
fn field_end(data: &[u8], mut pos: usize) -> usize {
    const ONES: u64 = 0x0101_0101_0101_0101;
    const HIGH: u64 = 0x8080_8080_8080_8080;
    while pos + 8 <= data.len() {
        let x = u64::from_le_bytes(data[pos..pos + 8].try_into().expect("8 bytes"));
        let below = x.wrapping_sub(0x21 * ONES) & !x & HIGH;
        let h = x ^ (b'#' as u64 * ONES);
        let hash = h.wrapping_sub(ONES) & !h & HIGH;
        let m = below | hash;
        if m == 0 {
            pos += 8;
            continue;
        }
        let i = pos + (m.trailing_zeros() / 8) as usize;
        if matches!(CLASS[data[i] as usize], BLANK | END) {
            return i;
        }
        pos = i + 1;
    }
    while pos < data.len() && !matches!(CLASS[data[pos] as usize], BLANK | END) {
        pos += 1;
    }
    pos
}

/// A cursor reading the fields of a chunk's lines in place, in one pass over
/// the bytes.
struct Cursor<'a> {
    data: &'a [u8],
    pos: usize,
    commas: bool,
    /// The chunk is valid UTF-8 (fields need no check of their own).
    utf8: bool,
    /// With commas: a comma was read, so one more field follows (maybe empty).
    pending: bool,
}

impl<'a> Cursor<'a> {
    fn skip_blanks(&mut self) {
        while self.pos < self.data.len() && is_blank(self.data[self.pos]) {
            self.pos += 1;
        }
    }

    /// Whether the current line has nothing more (its end, a comment or the
    /// buffer's end); blanks are skipped first.
    fn at_line_end(&mut self) -> bool {
        self.skip_blanks();
        self.pos == self.data.len() || ends_line(self.data[self.pos])
    }

    /// The next field of the current line, or `None` after its last.
    fn field(&mut self) -> Option<&'a [u8]> {
        if self.commas {
            if !self.pending {
                return None;
            }
            let start = self.pos;
            while self.pos < self.data.len() && CLASS[self.data[self.pos] as usize] < END {
                self.pos += 1;
            }
            let f = trim(&self.data[start..self.pos]);
            self.pending = self.data.get(self.pos) == Some(&b',');
            self.pos += self.pending as usize;
            Some(f)
        } else {
            if self.at_line_end() {
                return None;
            }
            let start = self.pos;
            self.pos = field_end(self.data, self.pos);
            Some(&self.data[start..self.pos])
        }
    }

    /// Moves past the current line's end (a comment, extra fields, the line
    /// break: `\n`, `\r\n` or `\r`).
    fn next_line(&mut self) {
        let rest = &self.data[self.pos..];
        match rest.iter().position(|&b| b == b'\n' || b == b'\r') {
            None => self.pos = self.data.len(),
            Some(i) => {
                let crlf = rest[i] == b'\r' && rest.get(i + 1) == Some(&b'\n');
                self.pos += i + 1 + crlf as usize;
            }
        }
    }

    /// Parses the current line (not blank) into `row` (`ncols` numbers) and
    /// returns the integer first field (0 without `int_first`).
    fn row(&mut self, opt: &Options, row: &mut [f64]) -> Result<i64, ErrorKind> {
        self.pending = true;
        let mut int = 0;
        let mut non_finite = false;
        for (k, slot) in row.iter_mut().enumerate() {
            let Some(f) = self.field() else {
                return Err(ErrorKind::FieldCount { found: k });
            };
            if k == 0 && opt.int_first {
                int = parse_i64(f).ok_or_else(|| ErrorKind::NotAnInteger(token(f)))?;
                *slot = 0.0;
                continue;
            }
            let x = parse_f64(f, self.utf8).ok_or_else(|| ErrorKind::NotANumber(token(f)))?;
            non_finite |= !x.is_finite();
            *slot = x;
        }
        if !opt.at_least {
            let mut found = opt.ncols;
            while self.field().is_some() {
                found += 1;
            }
            if found > opt.ncols {
                return Err(ErrorKind::FieldCount { found });
            }
        }
        if non_finite {
            return Err(ErrorKind::NonFinite);
        }
        Ok(int)
    }
}

/// A parsed chunk of lines: its rows were written to the caller's buffer.
struct Chunk {
    rows: usize,
    /// Lines in the chunk (rows, comments and blank lines).
    nlines: u64,
    lines: Vec<u64>,
    ints: Vec<i64>,
}

/// The most rows a buffer can hold: one a line.
fn max_rows(data: &[u8]) -> usize {
    data.iter().filter(|&&b| b == b'\n').count() + 1
}

/// Parses a chunk of whole lines into `values` (room for [`max_rows`] rows),
/// numbering its lines from 1.
fn parse_chunk(data: &[u8], opt: &Options, values: &mut [f64]) -> Result<Chunk, ParseError> {
    let mut out = Chunk {
        rows: 0,
        nlines: 0,
        lines: Vec::with_capacity(values.len() / opt.ncols),
        ints: Vec::new(),
    };
    let mut cur = Cursor {
        data,
        pos: 0,
        commas: opt.commas,
        utf8: std::str::from_utf8(data).is_ok(),
        pending: false,
    };
    let mut rows = values.chunks_exact_mut(opt.ncols);
    while cur.pos < data.len() {
        out.nlines += 1;
        if !cur.at_line_end() {
            let row = rows.next().expect("a row a line at most");
            match cur.row(opt, row) {
                Ok(int) => {
                    out.rows += 1;
                    out.lines.push(out.nlines);
                    if opt.int_first {
                        out.ints.push(int);
                    }
                }
                Err(kind) => {
                    return Err(ParseError {
                        line: out.nlines,
                        kind,
                    })
                }
            }
        }
        cur.next_line();
    }
    Ok(out)
}

/// Parses one buffer on the calling thread.
fn parse_serial(data: &[u8], opt: &Options) -> Result<Table, ParseError> {
    let mut values = vec![0.0; max_rows(data) * opt.ncols];
    let c = parse_chunk(data, opt, &mut values)?;
    values.truncate(c.rows * opt.ncols);
    Ok(Table {
        values,
        lines: c.lines,
        ints: c.ints,
    })
}

/// Buffers at least this large are split across threads (with the `parallel`
/// feature and more than one thread).
pub const PAR_MIN_BYTES: usize = 1 << 20;

/// Parses `data` (see the module's doc for the syntax). `ncols` must be at
/// least 1. An empty table (no data lines) is not an error here.
pub fn parse_table(data: &[u8], opt: &Options) -> Result<Table, ParseError> {
    assert!(opt.ncols >= 1, "a table has at least one column");
    let data = data.strip_prefix(b"\xef\xbb\xbf").unwrap_or(data);
    #[cfg(feature = "parallel")]
    {
        let threads = crate::batch::num_threads();
        if threads > 1 && data.len() >= PAR_MIN_BYTES {
            return parse_parallel(data, opt, threads);
        }
    }
    parse_serial(data, opt)
}

/// The buffer split at line ends into about `4 × threads` chunks, parsed in
/// parallel and joined in order; line numbers are shifted by the line counts
/// of the chunks before.
#[cfg(feature = "parallel")]
fn parse_parallel(data: &[u8], opt: &Options, threads: usize) -> Result<Table, ParseError> {
    use rayon::prelude::*;
    let pieces = 4 * threads;
    let mut bounds = vec![0];
    for k in 1..pieces {
        let at = (data.len() * k / pieces).max(*bounds.last().unwrap());
        // cut just after a '\n' (never inside "\r\n")
        let cut = match data[at..].iter().position(|&b| b == b'\n') {
            Some(i) => at + i + 1,
            None => data.len(),
        };
        bounds.push(cut);
    }
    bounds.push(data.len());
    bounds.dedup();
    let chunks: Vec<&[u8]> = bounds.windows(2).map(|w| &data[w[0]..w[1]]).collect();
    // every chunk parses into its own region of one buffer (room for a row
    // a line); the regions are then closed up, in order
    let room: Vec<usize> = chunks.par_iter().map(|c| max_rows(c) * opt.ncols).collect();
    let mut values = vec![0.0; room.iter().sum()];
    let mut regions = Vec::with_capacity(chunks.len());
    let mut rest = values.as_mut_slice();
    for &r in &room {
        let (head, tail) = rest.split_at_mut(r);
        regions.push(head);
        rest = tail;
    }
    let parts: Vec<_> = chunks
        .par_iter()
        .zip(regions.into_par_iter())
        .map(|(c, v)| parse_chunk(c, opt, v))
        .collect();
    let mut out = Table::default();
    let (mut offset, mut start, mut end) = (0, 0, 0);
    for (part, r) in parts.into_iter().zip(room) {
        match part {
            Ok(c) => {
                let n = c.rows * opt.ncols;
                values.copy_within(start..start + n, end);
                end += n;
                start += r;
                out.lines.extend(c.lines.iter().map(|l| l + offset));
                out.ints.extend_from_slice(&c.ints);
                offset += c.nlines;
            }
            // the first error, its line shifted by the lines of the chunks before
            Err(e) => {
                return Err(ParseError {
                    line: e.line + offset,
                    kind: e.kind,
                })
            }
        }
    }
    values.truncate(end);
    out.values = values;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opt(ncols: usize) -> Options {
        Options {
            ncols,
            commas: false,
            at_least: false,
            int_first: false,
        }
    }

    fn parse(s: &str, o: Options) -> Result<Table, ParseError> {
        parse_table(s.as_bytes(), &o)
    }

    fn err(line: u64, kind: ErrorKind) -> Result<Table, ParseError> {
        Err(ParseError { line, kind })
    }

    #[test]
    fn fields_comments_blank_lines_crlf_bom_tabs() {
        let s = "\u{feff}# header\r\n1 2\t 3\r\n\r\n  \t\n4 5 6 # trailing\r7\t8\t9";
        let t = parse(s, opt(3)).unwrap();
        assert_eq!(t.values, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
        assert_eq!(t.lines, [2, 5, 6]);
        assert!(t.ints.is_empty());
        assert_eq!(parse("", opt(2)).unwrap(), Table::default());
        assert_eq!(parse("# only\n\n", opt(2)).unwrap(), Table::default());
    }

    #[test]
    fn field_ends_eight_bytes_at_a_time() {
        let s = b"0123456789abcdef\x01ghij klmnopqrstuvwxyz#0123456789\tabc\x7f\xc3\xa9de\x0bfghijkl\rx";
        for pos in 0..s.len() {
            let mut e = pos;
            while e < s.len() && !matches!(CLASS[s[e] as usize], BLANK | END) {
                e += 1;
            }
            assert_eq!(field_end(s, pos), e, "{pos}");
        }
    }

    #[test]
    fn commas_and_extra_columns() {
        let o = Options {
            commas: true,
            at_least: true,
            ..opt(3)
        };
        let t = parse("#t,x\n1 , 2,3,x,\n4,5,6\n", o).unwrap();
        assert_eq!(t.values, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(t.lines, [2, 3]);
        assert_eq!(parse("1,,3\n", o), err(1, ErrorKind::NotANumber("".into())));
        assert_eq!(
            parse("1,2\n", o),
            err(1, ErrorKind::FieldCount { found: 2 })
        );
        let exact = Options {
            at_least: false,
            ..o
        };
        assert_eq!(
            parse("1,2,3,4\n", exact),
            err(1, ErrorKind::FieldCount { found: 4 })
        );
        // spaces do not separate fields with commas
        assert_eq!(
            parse("1 2,3,4\n", exact),
            err(1, ErrorKind::NotANumber("1 2".into()))
        );
    }

    #[test]
    fn integer_first_column() {
        let o = Options {
            commas: true,
            at_least: true,
            int_first: true,
            ..opt(2)
        };
        let t = parse("1403636579758555392,1.5\n-9223372036854775808,2\n", o).unwrap();
        assert_eq!(t.ints, [1403636579758555392, i64::MIN]);
        assert_eq!(t.values, [0.0, 1.5, 0.0, 2.0]);
        for bad in ["1.0", "9223372036854775808", "1e9", "", "+", "0x10"] {
            let s = format!("{bad},1\n");
            assert_eq!(
                parse(&s, o),
                err(1, ErrorKind::NotAnInteger(bad.into())),
                "{bad}"
            );
        }
        assert_eq!(parse("+12,1\n", o).unwrap().ints, [12]);
    }

    #[test]
    fn wrong_counts_and_tokens_name_the_first_bad_line() {
        let o = opt(3);
        assert_eq!(
            parse("1 2 3\n\n1 2\n1\n", o),
            err(3, ErrorKind::FieldCount { found: 2 })
        );
        assert_eq!(
            parse("1 2 3 4\n", o),
            err(1, ErrorKind::FieldCount { found: 4 })
        );
        assert_eq!(
            parse("1 2 3\n1 abc 3\n", o),
            err(2, ErrorKind::NotANumber("abc".into()))
        );
        for bad in ["1_0", "1,5", "e5", ".", "1e", "--1", "0x1p3", "1.2.3"] {
            let s = format!("1 {bad} 3\n");
            assert_eq!(parse(&s, o), err(1, ErrorKind::NotANumber(bad.into())));
        }
    }

    #[test]
    fn non_finite_tokens_are_rejected_with_their_line() {
        for bad in ["inf", "-inf", "nan", "NaN", "Infinity", "1e400", "-1e309"] {
            let s = format!("1 2 3\n1 {bad} 3\n");
            assert_eq!(parse(&s, opt(3)), err(2, ErrorKind::NonFinite), "{bad}");
        }
    }

    #[test]
    fn number_formats_and_extremes() {
        let s = "1e5 1E+05 -2.5e-3 .5 5. +7 0 -0 4.9e-324 1.7976931348623157e308 2e-400";
        let t = parse(s, opt(11)).unwrap();
        let want = [
            1e5,
            1e5,
            -2.5e-3,
            0.5,
            5.0,
            7.0,
            0.0,
            -0.0,
            4.9e-324,
            f64::MAX,
            0.0,
        ];
        for (a, b) in t.values.iter().zip(want) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
    }

    #[test]
    fn correctly_rounded_like_str_parse() {
        // 17-digit decimals and halfway cases: the bits `str::parse` gives
        // (correctly rounded) and, through it, the shortest repr round trip
        let mut x: u64 = 0x9e3779b97f4a7c15;
        let mut text = String::new();
        let mut want = Vec::new();
        for i in 0..3000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let v = f64::from_bits(x >> 2); // finite positives of every exponent
            let s = if i % 2 == 0 {
                format!("{v:.16e}")
            } else {
                format!("{v:?}")
            };
            want.push(s.parse::<f64>().unwrap());
            text.push_str(&s);
            text.push('\n');
        }
        let t = parse(&text, opt(1)).unwrap();
        assert_eq!(t.values.len(), want.len());
        for (a, b) in t.values.iter().zip(&want) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
        // halfway between two doubles (ties to even) and the largest subnormal
        let t = parse("9007199254740993 2.2250738585072011e-308", opt(2)).unwrap();
        assert_eq!(t.values, [9007199254740992.0, 2.225073858507201e-308]);
    }

    #[cfg(feature = "parallel")]
    #[test]
    fn parallel_chunks_keep_order_and_line_numbers() {
        let mut s = String::from("# header\r\n");
        let n = 120_000;
        for i in 0..n {
            s.push_str(&format!("{i} {}.25\r\n", i * 2));
            if i % 1000 == 0 {
                s.push_str("\n# comment\n");
            }
        }
        assert!(s.len() >= PAR_MIN_BYTES);
        let t = parse(&s, opt(2)).unwrap();
        let one = parse_serial(s.as_bytes(), &opt(2)).unwrap();
        assert_eq!(t, one);
        assert_eq!(t.lines.len(), n);
        assert_eq!(t.values[2 * (n - 1)], (n - 1) as f64);
        s.push_str("1 2 3\n");
        let bad = parse(&s, opt(2)).unwrap_err();
        let last = s.matches('\n').count() as u64;
        assert_eq!(
            bad,
            ParseError {
                line: last,
                kind: ErrorKind::FieldCount { found: 3 }
            }
        );
    }
}
