//! Tokens of OpenFOAM's file format, recognised with nom.
//!
//! The rules follow OpenFOAM's `ISstream::read`: `//` and `/* */` comments; punctuation
//! `; { } ( ) [ ] : , = + * /`; quoted strings with `\` escapes; `#{ ... #}` verbatim blocks;
//! `$name` / `${name}` variables; `#name` directives; numbers (a token starting with a digit,
//! `-`, `+` or `.` that reads as a number); words, which may contain balanced parentheses
//! (`div(phi,U)`, `List<scalar>`).

use nom::branch::alt;
use nom::bytes::complete::{tag, take_until, take_while, take_while1};
use nom::character::complete::{char as nchar, multispace1, not_line_ending};
use nom::combinator::{opt, recognize, value};
use nom::multi::many0_count;
use nom::sequence::{delimited, preceded};

use nom::{IResult, Parser};

/// A token borrowed from the input.
#[derive(Debug, Clone, PartialEq)]
pub enum Tok<'a> {
    /// Punctuation character.
    Punct(u8),
    /// Word.
    Word(&'a str),
    /// Quoted string, unescaped.
    Str(String),
    /// Integer.
    Label(i64),
    /// Floating-point number.
    Scalar(f64),
    /// `$name` (the name without `$` and braces).
    Var(&'a str),
    /// `#name` (the name without `#`).
    Directive(&'a str),
    /// `#{ ... #}` contents.
    Verbatim(&'a str),
}

/// Skip whitespace and comments. Fails (with the input at the comment) on an unterminated
/// block comment.
pub fn skip_ws(i: &[u8]) -> IResult<&[u8], ()> {
    value(
        (),
        many0_count(alt((
            value((), multispace1),
            value((), preceded(tag("//"), not_line_ending)),
            value((), delimited(tag("/*"), take_until("*/"), tag("*/"))),
        ))),
    )
    .parse(i)
}

/// True for characters that end a word at parenthesis depth 0 (control characters such as
/// NUL end it too: they are never part of a word).
#[inline]
fn word_end(c: u8) -> bool {
    c.is_ascii_whitespace()
        || matches!(c, b'"' | b'\'' | b';' | b'{' | b'}' | b'[' | b']')
        || c < 0x20
        || c == 0x7f
}

#[inline]
fn is_punct(c: u8) -> bool {
    matches!(
        c,
        b';' | b'{' | b'}' | b'(' | b')' | b'[' | b']' | b':' | b',' | b'=' | b'+' | b'*' | b'/'
    )
}

/// Recognise a word with balanced parentheses. Stops before an unbalanced `)`.
pub fn word(i: &[u8]) -> IResult<&[u8], &str> {
    let mut depth = 0usize;
    let mut n = 0;
    while n < i.len() {
        let c = i[n];
        if word_end(c) {
            break;
        }
        match c {
            b'(' => depth += 1,
            b')' => {
                if depth == 0 {
                    break;
                }
                depth -= 1;
            }
            b'/' if depth == 0 => break,
            b',' if depth == 0 => break,
            _ => {}
        }
        n += 1;
    }
    if n == 0 {
        return Err(nom::Err::Error(nom::error::Error::new(
            i,
            nom::error::ErrorKind::Alpha,
        )));
    }
    // A word must be valid UTF-8; fall back to lossless rejection otherwise.
    match std::str::from_utf8(&i[..n]) {
        Ok(s) => Ok((&i[n..], s)),
        Err(_) => Err(nom::Err::Error(nom::error::Error::new(
            i,
            nom::error::ErrorKind::Char,
        ))),
    }
}

/// Recognise the characters of a number: optional sign, digits, fraction, exponent.
pub fn number_text(i: &[u8]) -> IResult<&[u8], &[u8]> {
    recognize((
        opt(alt((nchar('-'), nchar('+')))),
        alt((
            recognize((
                take_while1(|c: u8| c.is_ascii_digit()),
                opt((nchar('.'), take_while(|c: u8| c.is_ascii_digit()))),
            )),
            recognize((nchar('.'), take_while1(|c: u8| c.is_ascii_digit()))),
        )),
        opt((
            alt((nchar('e'), nchar('E'))),
            opt(alt((nchar('-'), nchar('+')))),
            take_while1(|c: u8| c.is_ascii_digit()),
        )),
    ))
    .parse(i)
}

/// Parse a number token; `None` when the text is not a number or runs into a word.
#[inline]
pub fn number(i: &[u8]) -> Option<(&[u8], Tok<'static>)> {
    let (rest, txt) = number_text(i).ok()?;
    if let Some(&c) = rest.first() {
        if c.is_ascii_alphanumeric() || c == b'_' || c == b'.' {
            return None;
        }
    }
    // SAFETY-free: the recognised text is ASCII.
    let s = std::str::from_utf8(txt).ok()?;
    let is_int = !txt.iter().any(|&c| matches!(c, b'.' | b'e' | b'E'));
    if is_int {
        if let Ok(v) = s.parse::<i64>() {
            return Some((rest, Tok::Label(v)));
        }
    }
    s.parse::<f64>().ok().map(|v| (rest, Tok::Scalar(v)))
}

/// Fast unsigned/signed integer for the hot list loops. Returns `None` if the token is not a
/// plain integer.
#[inline]
pub fn fast_label(i: &[u8]) -> Option<(i64, usize)> {
    // up to 18 digits cannot overflow: plain arithmetic (two `lea` a digit, no overflow
    // checks); longer numbers take the checked loop
    let mut n = 0;
    let neg = match i.first() {
        Some(b'-') => {
            n = 1;
            true
        }
        Some(b'+') => {
            n = 1;
            false
        }
        _ => false,
    };
    let start = n;
    let mut v: u64 = 0;
    while n < i.len() {
        let d = i[n].wrapping_sub(b'0');
        if d > 9 {
            break;
        }
        v = v.wrapping_mul(10).wrapping_add(d as u64);
        n += 1;
    }
    let digits = n - start;
    if digits == 0 {
        return None;
    }
    if digits > 18 {
        return fast_label_checked(i);
    }
    if n < i.len() && !is_number_end(i[n]) {
        return None;
    }
    let v = v as i64;
    Some((if neg { -v } else { v }, n))
}

/// What may follow a number in the hot list loops.
#[inline(always)]
fn is_number_end(c: u8) -> bool {
    c.is_ascii_whitespace() || c == b')' || c == b'(' || c == b';' || c == b'}'
}

#[cold]
fn fast_label_checked(i: &[u8]) -> Option<(i64, usize)> {
    let mut n = 0;
    let neg = match i.first() {
        Some(b'-') => {
            n = 1;
            true
        }
        Some(b'+') => {
            n = 1;
            false
        }
        _ => false,
    };
    let start = n;
    let mut v: i64 = 0;
    while n < i.len() && i[n].is_ascii_digit() {
        v = v.checked_mul(10)?.checked_add((i[n] - b'0') as i64)?;
        n += 1;
    }
    if n == start {
        return None;
    }
    if n < i.len() {
        let c = i[n];
        if !(c.is_ascii_whitespace() || c == b')' || c == b'(' || c == b';' || c == b'}') {
            return None;
        }
    }
    Some((if neg { -v } else { v }, n))
}

/// Fast floating-point number for the hot list loops (also accepts `nan`, `inf`).
#[inline]
pub fn fast_scalar(i: &[u8]) -> Option<(f64, usize)> {
    // the common case in one pass: a plain decimal followed by the end of the token
    if let Some((v, n)) = decimal_prefix(i) {
        if n == i.len() || is_number_end(i[n]) {
            return Some((v, n));
        }
    }
    fast_scalar_token(i)
}

/// `fast_scalar` the long way: find the end of the token, then parse it.
fn fast_scalar_token(i: &[u8]) -> Option<(f64, usize)> {
    let mut n = 0;
    while n < i.len() {
        let c = i[n];
        if c.is_ascii_whitespace() || c == b')' || c == b'(' || c == b';' || c == b'}' {
            break;
        }
        n += 1;
    }
    if n == 0 {
        return None;
    }
    if let Some(v) = fast_decimal(&i[..n]) {
        return Some((v, n));
    }
    let s = std::str::from_utf8(&i[..n]).ok()?;
    let first = i[0];
    if !(first.is_ascii_digit() || matches!(first, b'-' | b'+' | b'.' | b'n' | b'i' | b'N' | b'I'))
    {
        return None;
    }
    s.parse::<f64>().ok().map(|v| (v, n))
}

/// Powers of ten that are exact in `f64`.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Clinger's fast path for a plain decimal `[+-](digits[.digits]|.digits)[(e|E)[+-]digits]`
/// spanning all of `t`: when the digits make an integer m <= 2^53 and the decimal exponent e
/// has |e| <= 22, m and 10^|e| are exact doubles and one IEEE multiplication or division
/// rounds the exact value correctly, which is what `str::parse::<f64>` returns (bit for
/// bit). `None` for anything else (the caller then uses `str::parse`).
#[inline]
pub fn fast_decimal(t: &[u8]) -> Option<f64> {
    match decimal_prefix(t)? {
        (v, n) if n == t.len() => Some(v),
        _ => None,
    }
}

/// The fast path of [`fast_decimal`] on the longest prefix of `t` in its grammar: the value
/// and the prefix length, or `None` when that prefix is not a number or is outside the fast
/// path. (An exponent is read to at most 4 digits; a longer one leaves a digit after the
/// prefix, which then is not a whole token.)
#[inline(always)]
fn decimal_prefix(t: &[u8]) -> Option<(f64, usize)> {
    let mut i = 0;
    let neg = match t.first() {
        Some(b'-') => {
            i = 1;
            true
        }
        Some(b'+') => {
            i = 1;
            false
        }
        _ => false,
    };
    let mut m: u64 = 0;
    let int_start = i;
    while i < t.len() && t[i].is_ascii_digit() {
        m = m.wrapping_mul(10).wrapping_add((t[i] - b'0') as u64);
        i += 1;
    }
    let mut nd = i - int_start;
    let mut frac = 0usize;
    if i < t.len() && t[i] == b'.' {
        i += 1;
        let fs = i;
        while i < t.len() && t[i].is_ascii_digit() {
            m = m.wrapping_mul(10).wrapping_add((t[i] - b'0') as u64);
            i += 1;
        }
        frac = i - fs;
        nd += frac;
    }
    // no digits at all, or so many that m may have wrapped
    if nd == 0 || nd > 19 {
        return None;
    }
    let mut e: i32 = 0;
    if i < t.len() && (t[i] == b'e' || t[i] == b'E') {
        i += 1;
        let eneg = match t.get(i) {
            Some(b'-') => {
                i += 1;
                true
            }
            Some(b'+') => {
                i += 1;
                false
            }
            _ => false,
        };
        let es = i;
        while i < t.len() && t[i].is_ascii_digit() && i - es < 4 {
            e = e * 10 + (t[i] - b'0') as i32;
            i += 1;
        }
        if i == es {
            return None;
        }
        if eneg {
            e = -e;
        }
    }
    if m > (1u64 << 53) {
        return None;
    }
    let e = e - frac as i32;
    let v = m as f64;
    let v = if e >= 0 {
        *POW10.get(e as usize)? * v
    } else {
        v / *POW10.get((-e) as usize)?
    };
    Some((if neg { -v } else { v }, i))
}

/// Parse a quoted string (input starts at the opening quote).
pub fn quoted(i: &[u8]) -> IResult<&[u8], String> {
    let q = i[0];
    let mut out = Vec::new();
    let mut n = 1;
    while n < i.len() {
        let c = i[n];
        if c == b'\\' && n + 1 < i.len() {
            let d = i[n + 1];
            match d {
                b'"' | b'\'' | b'\\' => out.push(d),
                b'\n' => {}
                _ => {
                    out.push(c);
                    out.push(d);
                }
            }
            n += 2;
            continue;
        }
        if c == q {
            return Ok((&i[n + 1..], String::from_utf8_lossy(&out).into_owned()));
        }
        out.push(c);
        n += 1;
    }
    Err(nom::Err::Failure(nom::error::Error::new(
        i,
        nom::error::ErrorKind::Char,
    )))
}

/// Variable name after `$`: `${...}` or a run of name characters (`:`, `.` and `/` for scope).
pub fn var_name(i: &[u8]) -> IResult<&[u8], &str> {
    let (rest, name) = alt((
        braced,
        take_while1(|c: u8| c.is_ascii_alphanumeric() || matches!(c, b'_' | b'.' | b':' | b'/')),
    ))
    .parse(i)?;
    let s = std::str::from_utf8(name)
        .map_err(|_| nom::Err::Error(nom::error::Error::new(i, nom::error::ErrorKind::Char)))?;
    Ok((rest, s))
}

/// `{...}` with nested braces; returns the inside.
fn braced(i: &[u8]) -> IResult<&[u8], &[u8]> {
    let fail = || nom::Err::Error(nom::error::Error::new(i, nom::error::ErrorKind::Char));
    if i.first() != Some(&b'{') {
        return Err(fail());
    }
    let mut depth = 0;
    for (k, &c) in i.iter().enumerate() {
        match c {
            b'{' => depth += 1,
            b'}' => {
                depth -= 1;
                if depth == 0 {
                    return Ok((&i[k + 1..], &i[1..k]));
                }
            }
            b'\n' | b';' => break,
            _ => {}
        }
    }
    Err(fail())
}

/// Read one token (input must be at a non-space character). `Err` carries a message.
pub fn token(i: &[u8]) -> Result<(&[u8], Tok<'_>), &'static str> {
    let c = i[0];
    match c {
        b'"' | b'\'' => match quoted(i) {
            Ok((r, s)) => Ok((r, Tok::Str(s))),
            Err(_) => Err("unterminated quoted string"),
        },
        b'#' => {
            if i.get(1) == Some(&b'{') {
                match take_until::<_, _, nom::error::Error<&[u8]>>("#}").parse(&i[2..]) {
                    Ok((r, body)) => Ok((
                        &r[2..],
                        Tok::Verbatim(std::str::from_utf8(body).unwrap_or("")),
                    )),
                    Err(_) => Err("unterminated verbatim block '#{' (no matching '#}')"),
                }
            } else {
                match word(&i[1..]) {
                    Ok((r, w)) => Ok((r, Tok::Directive(w))),
                    Err(_) => Err("expected a directive name after '#'"),
                }
            }
        }
        b'$' => match var_name(&i[1..]) {
            Ok((r, w)) => Ok((r, Tok::Var(w))),
            Err(_) => Err("expected a variable name after '$'"),
        },
        b'-' | b'+' | b'.' | b'0'..=b'9' => {
            if let Some((r, t)) = number(i) {
                Ok((r, t))
            } else if c == b'+' {
                Ok((&i[1..], Tok::Punct(c)))
            } else {
                match word(i) {
                    Ok((r, w)) => Ok((r, Tok::Word(w))),
                    Err(_) => Ok((&i[1..], Tok::Punct(c))),
                }
            }
        }
        _ if is_punct(c) => Ok((&i[1..], Tok::Punct(c))),
        _ if c < 0x20 || c == 0x7f => Err(
            "invalid control character (NUL or other binary byte) in text: binary data needs 'format binary' in the FoamFile header",
        ),
        _ => match word(i) {
            Ok((r, w)) => Ok((r, Tok::Word(w))),
            Err(_) => Err("invalid text: this word is not valid UTF-8 (a file in another encoding? convert it to UTF-8)"),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn toks(s: &str) -> Vec<Tok<'_>> {
        let mut i = s.as_bytes();
        let mut v = vec![];
        loop {
            i = skip_ws(i).unwrap().0;
            if i.is_empty() {
                break;
            }
            let (r, t) = token(i).unwrap();
            v.push(t);
            i = r;
        }
        v
    }

    #[test]
    fn words_and_numbers() {
        let t = toks("div(phi,U) Gauss linear; 1e-05 -3 .5 List<scalar> 3(1 2 3)");
        assert_eq!(t[0], Tok::Word("div(phi,U)"));
        assert_eq!(t[3], Tok::Punct(b';'));
        assert_eq!(t[4], Tok::Scalar(1e-5));
        assert_eq!(t[5], Tok::Label(-3));
        assert_eq!(t[6], Tok::Scalar(0.5));
        assert_eq!(t[7], Tok::Word("List<scalar>"));
        assert_eq!(t[8], Tok::Label(3));
        assert_eq!(t[9], Tok::Punct(b'('));
    }

    #[test]
    fn comments_strings_vars() {
        let t = toks("a /* x */ \"b\\\"c\" // q\n $:a.b ${x} #include #{ code #}");
        assert_eq!(t[0], Tok::Word("a"));
        assert_eq!(t[1], Tok::Str("b\"c".into()));
        assert_eq!(t[2], Tok::Var(":a.b"));
        assert_eq!(t[3], Tok::Var("x"));
        assert_eq!(t[4], Tok::Directive("include"));
        assert_eq!(t[5], Tok::Verbatim(" code "));
    }

    #[test]
    fn fast_decimal_matches_std_parse() {
        let cases = [
            "0",
            "-0",
            "+0",
            "0.0",
            "-0.0",
            "1",
            "1.",
            ".5",
            "-.5",
            "+.5e-3",
            "0.1",
            "0.2",
            "0.3",
            "0.02307329455",
            "0.0230733",
            "0.9999999999",
            "1e22",
            "1e-22",
            "123456789e-22",
            "9007199254740992",
            "9007199254740993",
            "1.7976931348623157e308",
            "2.2250738585072014e-308",
            "5e-324",
            "1e23",
            "1e-23",
            "12345678901234567890",
            "0.070000000000000007",
            "3.14159265358979",
            "-2.718281828459045",
            "1E+05",
            "1e0",
            "1e-0",
            "1e00001",
            "123.456e-7",
            "0.000001",
            "4.9406564584124654e-324",
            "1e",
            "1e+",
            ".",
            "-",
            "+",
            "e5",
            "1.2.3",
            "1e5e",
            "0x10",
            "nan",
            "inf",
            "1_0",
            "00000000000000000001",
        ];
        for c in cases {
            let std = c.parse::<f64>().ok();
            if let Some(v) = fast_decimal(c.as_bytes()) {
                assert_eq!(Some(v.to_bits()), std.map(f64::to_bits), "{c}");
            }
            let fs = fast_scalar(c.as_bytes()).map(|(v, _)| v.to_bits());
            let want = if c.starts_with(|x: char| x.is_ascii_digit() || "-+.niNI".contains(x)) {
                std.map(f64::to_bits)
            } else {
                None
            };
            assert_eq!(fs, want, "{c}");
        }
        // the one-pass paths agree with the token-at-a-time ones they shortcut (these are the
        // earlier implementations, kept as the fallbacks)
        let suffixes = [
            "", " 1", ")", "(", ";", "}", "\n", "\t", "x", "e", "e5", ".", "5", "_", "\u{c}",
        ];
        let labels = [
            "0",
            "-0",
            "+0",
            "7",
            "-12",
            "123456789012345678",
            "1234567890123456789",
            "9223372036854775807",
            "9223372036854775808",
            "-9223372036854775808",
            "99999999999999999999",
            "+",
            "-",
            "",
            "x1",
            "1x",
            "00012",
        ];
        for c in cases.iter().chain(labels.iter()) {
            for suf in suffixes {
                let t = format!("{c}{suf}");
                let b = t.as_bytes();
                assert_eq!(
                    fast_scalar(b).map(|(v, n)| (v.to_bits(), n)),
                    fast_scalar_token(b).map(|(v, n)| (v.to_bits(), n)),
                    "scalar {t:?}"
                );
                assert_eq!(fast_label(b), fast_label_checked(b), "label {t:?}");
            }
        }
        // a sweep of short decimals, all of which take the fast path
        let mut x: u64 = 0x9E3779B97F4A7C15;
        let mut hits = 0;
        for _ in 0..200_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let digits = 1 + (x % 17) as usize;
            let m = x % 10u64.pow(digits as u32);
            let point = (x >> 40) as usize % (digits + 1);
            let mut s = format!("{m:0digits$}");
            s.insert(point, '.');
            if x & (1 << 20) != 0 {
                s = format!("-{s}");
            }
            if x & (1 << 21) != 0 {
                s = format!("{s}e{}", ((x >> 24) % 30) as i64 - 15);
            }
            let std = s.parse::<f64>().unwrap();
            let fast = fast_scalar(s.as_bytes()).unwrap().0;
            assert_eq!(fast.to_bits(), std.to_bits(), "{s}");
            hits += fast_decimal(s.as_bytes()).is_some() as usize;
            let closed = format!("{s})");
            assert_eq!(
                fast_scalar(closed.as_bytes()),
                Some((fast, s.len())),
                "{closed}"
            );
        }
        assert!(hits > 150_000, "fast path taken {hits} times");
    }

    #[test]
    fn dimensions() {
        let t = toks("[0 2 -1 0 0 0 0]");
        assert_eq!(t[0], Tok::Punct(b'['));
        assert_eq!(t[3], Tok::Label(-1));
        assert_eq!(t[8], Tok::Punct(b']'));
    }
}
