//! A value that depends on time, as OpenFOAM's `Function1` writes it inline in an entry:
//!
//! ```text
//! omega           10;                          // a constant
//! omega           constant 10;                 // the same
//! uniformValue    uniform (1 0 0);             // `uniform` is `constant`
//! uniformValue    table ((0 (0 0 0)) (1 (2 0 0)) (5 (2 0 0)));
//! ```
//!
//! `table` interpolates linearly between its (time value) pairs and clamps outside them
//! (OpenFOAM's defaults `interpolationScheme linear; outOfBounds clamp;`). Other Function1
//! types (`tableFile`, `sine`, `polynomial`, the dictionary form) are not supported and are
//! reported with the supported list.

use crate::io::foam::{Item, List};

/// Supported Function1 types.
pub const VALID_FUNCTION1: &[&str] = &["constant", "uniform", "table"];

/// A time function of values with `width` components.
#[derive(Debug, Clone, PartialEq)]
pub enum Function1 {
    /// One value (its components).
    Constant(Vec<f64>),
    /// (time, value) pairs, times increasing.
    Table {
        /// Times.
        times: Vec<f64>,
        /// `times.len() * width` components.
        values: Vec<f64>,
        /// Components per value.
        width: usize,
    },
}

/// All numbers of `items`, flattened through lists (`(1 2 3)`, `((0 1) (2 3))`); `None` when
/// a non-number occurs.
pub fn numbers(items: &[Item]) -> Option<Vec<f64>> {
    let mut out = vec![];
    for i in items {
        push_numbers(i, &mut out)?;
    }
    Some(out)
}

fn push_numbers(i: &Item, out: &mut Vec<f64>) -> Option<()> {
    match i {
        Item::Label(x) => out.push(*x as f64),
        Item::Scalar(x) => out.push(*x),
        Item::List(l) | Item::Paren(l) => match l {
            List::Labels(v) => out.extend(v.iter().map(|&x| x as f64)),
            List::Scalars(v) => out.extend_from_slice(v),
            List::Tuples { data, .. } => out.extend_from_slice(data),
            List::Items(v) => {
                for x in v {
                    push_numbers(x, out)?;
                }
            }
            _ => return None,
        },
        _ => return None,
    }
    Some(())
}

/// The numbers of one table row `(t v)`. A row whose time is an integer equal to the number
/// of components of its value, `(3 (2 4 0))`, reads as the sized list `3(2 4 0)` in the
/// generic parser; the count is the time then, and is put back.
fn row_numbers(i: &Item) -> Option<Vec<f64>> {
    match i.as_list()? {
        List::LabelLists { offsets, data } if offsets.len() == 2 => {
            let mut c = vec![data.len() as f64];
            c.extend(data.iter().map(|&x| x as f64));
            Some(c)
        }
        List::Items(v) if v.len() == 1 && matches!(v[0], Item::List(_)) => {
            let l = v[0].as_list()?;
            let mut c = vec![l.len() as f64];
            c.extend(numbers(std::slice::from_ref(&v[0]))?);
            Some(c)
        }
        _ => numbers(std::slice::from_ref(i)),
    }
}

impl Function1 {
    /// Parse the items of an entry for values of `width` components. The error text names
    /// what was wrong (the caller adds the location).
    pub fn parse(items: &[Item], width: usize) -> Result<Self, String> {
        let constant = |rest: &[Item]| -> Result<Self, String> {
            match numbers(rest) {
                Some(c) if c.len() == width => Ok(Function1::Constant(c)),
                _ => Err(format!(
                    "expected a value of {width} component{}",
                    if width == 1 { "" } else { "s" }
                )),
            }
        };
        match items.first() {
            Some(Item::Word(w)) => match w.as_str() {
                "constant" | "uniform" => constant(&items[1..]),
                "table" => Self::parse_table(&items[1..], width),
                other => Err(format!(
                    "unknown Function1 type '{other}' (valid: {})",
                    VALID_FUNCTION1.join(", ")
                )),
            },
            Some(_) => constant(items),
            None => Err("empty entry".into()),
        }
    }

    fn parse_table(rest: &[Item], width: usize) -> Result<Self, String> {
        let bad = || format!("table: expected ((t0 v0) (t1 v1) ...) with {width}-component values");
        let list = match rest {
            [i] => i.as_list().ok_or_else(bad)?,
            _ => return Err(bad()),
        };
        let w = width + 1;
        let rows: Vec<Vec<f64>> = match list {
            List::Tuples { width: tw, data } if *tw == w => {
                data.chunks_exact(w).map(|c| c.to_vec()).collect()
            }
            List::Items(v) => v
                .iter()
                .map(|i| row_numbers(i).filter(|c| c.len() == w))
                .collect::<Option<_>>()
                .ok_or_else(bad)?,
            _ => return Err(bad()),
        };
        if rows.is_empty() {
            return Err("table: no (time value) pairs".into());
        }
        let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
        if times.windows(2).any(|t| t[1] <= t[0]) {
            return Err("table: times must increase".into());
        }
        let values = rows.iter().flat_map(|r| r[1..].iter().copied()).collect();
        Ok(Function1::Table {
            times,
            values,
            width,
        })
    }

    /// True for a constant.
    pub fn is_constant(&self) -> bool {
        matches!(self, Function1::Constant(_))
    }

    /// The value at time `t` (components).
    pub fn value(&self, t: f64) -> Vec<f64> {
        match self {
            Function1::Constant(c) => c.clone(),
            Function1::Table {
                times,
                values,
                width,
            } => {
                let w = *width;
                let at = |i: usize| values[i * w..(i + 1) * w].to_vec();
                let n = times.len();
                if t <= times[0] {
                    return at(0);
                }
                if t >= times[n - 1] {
                    return at(n - 1);
                }
                // first time greater than t
                let i = times.partition_point(|&x| x <= t);
                let (t0, t1) = (times[i - 1], times[i]);
                let s = (t - t0) / (t1 - t0);
                let (a, b) = (at(i - 1), at(i));
                a.iter().zip(&b).map(|(a, b)| a + s * (b - a)).collect()
            }
        }
    }

    /// The scalar value at time `t` (first component).
    pub fn scalar(&self, t: f64) -> f64 {
        self.value(t)[0]
    }
}
