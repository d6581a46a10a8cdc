//! `#eval{ expr }` / `#eval "expr"`: OpenFOAM's scalar expression evaluation in dictionaries
//! (it compiles no code, unlike `#calc` and `#codeStream`, which are refused).
//!
//! Supported: numbers, `+ - * / %`, `^` (power), parentheses, unary minus, comparison-free
//! scalar functions `sin cos tan asin acos atan atan2 sinh cosh tanh sqrt cbrt exp log log10
//! pow hypot mag abs sign floor ceil round min max degToRad radToDeg pi() e()`; `$var` and
//! `${var}` are replaced by the variable's value before evaluation.

/// Evaluate a scalar expression (variables already substituted). `Err` says what is wrong.
pub fn eval_scalar(expr: &str) -> Result<f64, String> {
    let mut p = P {
        s: expr.as_bytes(),
        i: 0,
        depth: 0,
    };
    let v = p.expr()?;
    p.ws();
    if p.i != p.s.len() {
        return Err(format!("unexpected '{}' in expression", &expr[p.i..]));
    }
    Ok(v)
}

/// Deepest nesting of parentheses, signs and powers (each level is a few stack frames).
const MAX_DEPTH: usize = 200;

struct P<'a> {
    s: &'a [u8],
    i: usize,
    depth: usize,
}

impl P<'_> {
    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }
    fn peek(&mut self) -> Option<u8> {
        self.ws();
        self.s.get(self.i).copied()
    }
    fn expr(&mut self) -> Result<f64, String> {
        let mut v = self.term()?;
        while let Some(c @ (b'+' | b'-')) = self.peek() {
            self.i += 1;
            let r = self.term()?;
            v = if c == b'+' { v + r } else { v - r };
        }
        Ok(v)
    }
    fn term(&mut self) -> Result<f64, String> {
        let mut v = self.unary()?;
        while let Some(c @ (b'*' | b'/' | b'%')) = self.peek() {
            self.i += 1;
            let r = self.unary()?;
            v = match c {
                b'*' => v * r,
                b'/' => v / r,
                _ => v % r,
            };
        }
        Ok(v)
    }
    fn unary(&mut self) -> Result<f64, String> {
        // every recursion (parentheses, arguments, signs, powers) passes here
        if self.depth >= MAX_DEPTH {
            return Err(format!(
                "expression nested too deeply (more than {MAX_DEPTH} levels)"
            ));
        }
        self.depth += 1;
        let r = self.unary_inner();
        self.depth -= 1;
        r
    }
    fn unary_inner(&mut self) -> Result<f64, String> {
        match self.peek() {
            Some(b'-') => {
                self.i += 1;
                Ok(-self.unary()?)
            }
            Some(b'+') => {
                self.i += 1;
                self.unary()
            }
            _ => self.power(),
        }
    }
    fn power(&mut self) -> Result<f64, String> {
        let b = self.primary()?;
        if self.peek() == Some(b'^') {
            self.i += 1;
            let e = self.unary()?;
            return Ok(b.powf(e));
        }
        Ok(b)
    }
    fn primary(&mut self) -> Result<f64, String> {
        match self.peek() {
            Some(b'(') => {
                self.i += 1;
                let v = self.expr()?;
                if self.peek() != Some(b')') {
                    return Err("missing ')'".into());
                }
                self.i += 1;
                Ok(v)
            }
            Some(c) if c.is_ascii_digit() || c == b'.' => {
                let st = self.i;
                while self.i < self.s.len()
                    && (self.s[self.i].is_ascii_digit() || self.s[self.i] == b'.')
                {
                    self.i += 1;
                }
                if self.i < self.s.len() && matches!(self.s[self.i], b'e' | b'E') {
                    let save = self.i;
                    self.i += 1;
                    if self.i < self.s.len() && matches!(self.s[self.i], b'+' | b'-') {
                        self.i += 1;
                    }
                    if self.i < self.s.len() && self.s[self.i].is_ascii_digit() {
                        while self.i < self.s.len() && self.s[self.i].is_ascii_digit() {
                            self.i += 1;
                        }
                    } else {
                        self.i = save;
                    }
                }
                let t = std::str::from_utf8(&self.s[st..self.i]).unwrap_or("");
                t.parse::<f64>().map_err(|_| format!("bad number '{t}'"))
            }
            Some(c) if c.is_ascii_alphabetic() => {
                let st = self.i;
                while self.i < self.s.len()
                    && (self.s[self.i].is_ascii_alphanumeric() || self.s[self.i] == b'_')
                {
                    self.i += 1;
                }
                let name = std::str::from_utf8(&self.s[st..self.i])
                    .unwrap_or("")
                    .to_string();
                let mut args = vec![];
                if self.peek() == Some(b'(') {
                    self.i += 1;
                    if self.peek() == Some(b')') {
                        self.i += 1;
                    } else {
                        loop {
                            args.push(self.expr()?);
                            match self.peek() {
                                Some(b',') => self.i += 1,
                                Some(b')') => {
                                    self.i += 1;
                                    break;
                                }
                                _ => return Err(format!("missing ')' after arguments of {name}")),
                            }
                        }
                    }
                }
                call(&name, &args)
            }
            Some(c) => Err(format!("unexpected '{}'", c as char)),
            None => Err("expression ends early".into()),
        }
    }
}

fn call(name: &str, a: &[f64]) -> Result<f64, String> {
    let n = |k: usize| -> Result<(), String> {
        if a.len() == k {
            Ok(())
        } else {
            Err(format!("{name} takes {k} argument(s), {} given", a.len()))
        }
    };
    let one = |f: fn(f64) -> f64| -> Result<f64, String> {
        n(1)?;
        Ok(f(a[0]))
    };
    match name {
        "pi" => n(0).map(|_| std::f64::consts::PI),
        "e" => n(0).map(|_| std::f64::consts::E),
        "sin" => one(f64::sin),
        "cos" => one(f64::cos),
        "tan" => one(f64::tan),
        "asin" => one(f64::asin),
        "acos" => one(f64::acos),
        "atan" => one(f64::atan),
        "sinh" => one(f64::sinh),
        "cosh" => one(f64::cosh),
        "tanh" => one(f64::tanh),
        "sqrt" => one(f64::sqrt),
        "cbrt" => one(f64::cbrt),
        "exp" => one(f64::exp),
        "log" => one(f64::ln),
        "log10" => one(f64::log10),
        "mag" | "abs" => one(f64::abs),
        "sign" => one(|x| if x >= 0.0 { 1.0 } else { -1.0 }),
        "floor" => one(f64::floor),
        "ceil" => one(f64::ceil),
        "round" => one(f64::round),
        "degToRad" => one(f64::to_radians),
        "radToDeg" => one(f64::to_degrees),
        "atan2" => n(2).map(|_| a[0].atan2(a[1])),
        "pow" => n(2).map(|_| a[0].powf(a[1])),
        "hypot" => n(2).map(|_| a[0].hypot(a[1])),
        "min" if !a.is_empty() => Ok(a.iter().cloned().fold(f64::INFINITY, f64::min)),
        "max" if !a.is_empty() => Ok(a.iter().cloned().fold(f64::NEG_INFINITY, f64::max)),
        _ => Err(format!(
            "unknown function or name '{name}' in #eval (valid: pi e sin cos tan asin acos atan atan2 sinh cosh tanh sqrt cbrt exp log log10 pow hypot mag abs sign floor ceil round min max degToRad radToDeg)"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn arithmetic() {
        assert_eq!(eval_scalar("1 + 2*3").unwrap(), 7.0);
        assert_eq!(eval_scalar("-1.0*2.5e-1").unwrap(), -0.25);
        assert_eq!(eval_scalar("2^3^2").unwrap(), 512.0);
        assert!((eval_scalar("20*pi()").unwrap() - 20.0 * std::f64::consts::PI).abs() < 1e-12);
        assert!(
            (eval_scalar("-1.0*sin(degToRad(22.5))*0.5").unwrap()
                + 0.5 * 22.5f64.to_radians().sin())
            .abs()
                < 1e-15
        );
        assert_eq!(eval_scalar("(1 - (1.0 + 0.2)*2)").unwrap(), -1.4);
        assert!(eval_scalar("1 +").is_err());
        assert!(eval_scalar("system(1)").is_err());
    }
}
