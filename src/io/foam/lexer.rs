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
    let s = std::str::from_utf8(&i[..n]).ok()?;
    let first = i[0];
    if !(first.is_ascii_digit() || matches!(first, b'-' | b'+' | b'.' | b'n' | b'i' | b'N' | b'I'))
    {
        return None;
    }
    s.parse::<f64>().ok().map(|v| (v, n))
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
    fn dimensions() {
        let t = toks("[0 2 -1 0 0 0 0]");
        assert_eq!(t[0], Tok::Punct(b'['));
        assert_eq!(t[3], Tok::Label(-1));
        assert_eq!(t[8], Tok::Punct(b']'));
    }
}
