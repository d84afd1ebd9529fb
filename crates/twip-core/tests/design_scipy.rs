//! `twip_core::design` against SciPy: `tests/data/design_scipy.json`, written by
//! `tools/reference/design_scipy.py` (numpy 2.4.6, scipy 1.17.1; the file records the versions).
//!
//! Relative errors are normwise: `max |ours − scipy| / max |scipy|` over the entries of a matrix
//! or vector. Run with `--nocapture` to see the measured errors.

use twip_core::design::{Eigenvalues, Mat4, Vec4, care, dare, dlqr, eigenvalues, lqr, place, zoh};
use twip_core::{Model, Params, linearize};

const DATA: &str = include_str!("data/design_scipy.json");

// ---------------------------------------------------------------- a small JSON reader
// (numbers, strings, arrays and objects: all the generator writes; no serde in the core's deps)

#[derive(Debug, Clone)]
enum Json {
    Num(f64),
    Str(String),
    Arr(Vec<Json>),
    Obj(Vec<(String, Json)>),
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
}

impl Parser<'_> {
    fn ws(&mut self) {
        while self.s.get(self.i).is_some_and(|c| c.is_ascii_whitespace()) {
            self.i += 1;
        }
    }
    fn eat(&mut self, c: u8) {
        self.ws();
        assert_eq!(self.s.get(self.i), Some(&c), "expected {:?} at {}", c as char, self.i);
        self.i += 1;
    }
    fn value(&mut self) -> Json {
        self.ws();
        match self.s[self.i] {
            b'{' => {
                self.i += 1;
                let mut out = Vec::new();
                self.ws();
                if self.s[self.i] == b'}' {
                    self.i += 1;
                    return Json::Obj(out);
                }
                loop {
                    let Json::Str(k) = self.value() else { panic!("key") };
                    self.eat(b':');
                    out.push((k, self.value()));
                    self.ws();
                    match self.s[self.i] {
                        b',' => self.i += 1,
                        b'}' => {
                            self.i += 1;
                            return Json::Obj(out);
                        }
                        c => panic!("unexpected {:?}", c as char),
                    }
                }
            }
            b'[' => {
                self.i += 1;
                let mut out = Vec::new();
                self.ws();
                if self.s[self.i] == b']' {
                    self.i += 1;
                    return Json::Arr(out);
                }
                loop {
                    out.push(self.value());
                    self.ws();
                    match self.s[self.i] {
                        b',' => self.i += 1,
                        b']' => {
                            self.i += 1;
                            return Json::Arr(out);
                        }
                        c => panic!("unexpected {:?}", c as char),
                    }
                }
            }
            b'"' => {
                self.i += 1;
                let start = self.i;
                while self.s[self.i] != b'"' {
                    assert_ne!(self.s[self.i], b'\\', "escapes are not used by the generator");
                    self.i += 1;
                }
                let out = std::str::from_utf8(&self.s[start..self.i]).unwrap().to_owned();
                self.i += 1;
                Json::Str(out)
            }
            _ => {
                let start = self.i;
                while self
                    .s
                    .get(self.i)
                    .is_some_and(|c| matches!(c, b'-' | b'+' | b'.' | b'e' | b'E' | b'0'..=b'9'))
                {
                    self.i += 1;
                }
                let t = std::str::from_utf8(&self.s[start..self.i]).unwrap();
                Json::Num(t.parse().unwrap_or_else(|_| panic!("number {t:?}")))
            }
        }
    }
}

impl Json {
    fn parse(s: &str) -> Json {
        let mut p = Parser { s: s.as_bytes(), i: 0 };
        let v = p.value();
        p.ws();
        assert_eq!(p.i, s.len(), "trailing data");
        v
    }
    fn get(&self, key: &str) -> &Json {
        match self {
            Json::Obj(kv) => &kv.iter().find(|(k, _)| k == key).unwrap_or_else(|| panic!("no {key}")).1,
            _ => panic!("not an object"),
        }
    }
    fn arr(&self) -> &[Json] {
        match self {
            Json::Arr(v) => v,
            _ => panic!("not an array"),
        }
    }
    fn num(&self) -> f64 {
        match self {
            Json::Num(x) => *x,
            _ => panic!("not a number"),
        }
    }
    fn str(&self) -> &str {
        match self {
            Json::Str(s) => s,
            _ => panic!("not a string"),
        }
    }
    fn vec4(&self) -> Vec4 {
        let v: Vec<f64> = self.arr().iter().map(Json::num).collect();
        v.try_into().unwrap()
    }
    fn mat4(&self) -> Mat4 {
        let v: Vec<Vec4> = self.arr().iter().map(Json::vec4).collect();
        v.try_into().unwrap()
    }
    fn eig(&self) -> Eigenvalues {
        let v: Vec<(f64, f64)> = self.arr().iter().map(|z| (z.arr()[0].num(), z.arr()[1].num())).collect();
        sorted(v.try_into().unwrap())
    }
}

fn data() -> Json {
    Json::parse(DATA)
}

// ---------------------------------------------------------------- comparisons

fn rel_vec(x: &[f64], y: &[f64]) -> f64 {
    let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let err = x.iter().zip(y).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    if scale == 0.0 { err } else { err / scale }
}

fn rel_mat(x: &Mat4, y: &Mat4) -> f64 {
    rel_vec(x.as_flattened(), y.as_flattened())
}

fn sorted(mut e: Eigenvalues) -> Eigenvalues {
    e.sort_unstable_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
    e
}

/// Largest distance between the sorted eigenvalue lists.
fn eig_dist(x: &Eigenvalues, y: &Eigenvalues) -> f64 {
    sorted(*x).iter().zip(&sorted(*y)).fold(0.0f64, |m, (a, b)| m.max((a.0 - b.0).hypot(a.1 - b.1)))
}

fn close_mat(what: &str, x: &Mat4, y: &Mat4, tol: f64) -> f64 {
    let e = rel_mat(x, y);
    assert!(e <= tol, "{what}: relative error {e:e} > {tol:e}\n ours  {x:?}\n scipy {y:?}");
    e
}

fn close_vec(what: &str, x: &Vec4, y: &Vec4, tol: f64) -> f64 {
    let e = rel_vec(x, y);
    assert!(e <= tol, "{what}: relative error {e:e} > {tol:e}\n ours  {x:?}\n scipy {y:?}");
    e
}

// ---------------------------------------------------------------- tests

#[test]
fn reference_model_is_the_crates_linearization() {
    // The script recomputes A, B from the formulas of linearize.rs in the same operation order.
    let d = data();
    let lin = linearize(&Model::try_new(Params::<f64>::paper()).unwrap());
    let p = d.get("paper");
    assert_eq!(p.get("a").mat4(), lin.a);
    assert_eq!(p.get("b").vec4(), lin.b);
    let pi = Params::<f64>::paper().pi();
    assert_eq!(p.get("pi").vec4(), pi.0);
}

#[test]
fn zoh_matches_cont2discrete() {
    let d = data();
    let mut worst = 0.0f64;
    for c in d.get("zoh").arr() {
        let z = zoh(&c.get("a").mat4(), &c.get("b").vec4(), c.get("dt").num()).unwrap();
        let name = c.get("name").str();
        worst = worst.max(close_mat(name, &z.a, &c.get("ad").mat4(), 1e-13));
        worst = worst.max(close_vec(name, &z.b, &c.get("bd").vec4(), 1e-13));
    }
    println!("ZOH: max relative error vs scipy.signal.cont2discrete {worst:.2e}");
}

#[test]
fn care_and_lqr_match_solve_continuous_are() {
    let d = data();
    let (mut wp, mut wk, mut we, mut wr) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for c in d.get("care").arr() {
        let name = c.get("name").str();
        let (a, b, q, r) = (c.get("a").mat4(), c.get("b").vec4(), c.get("q").mat4(), c.get("r").num());
        let sol = care(&a, &b, &q, r).unwrap();
        let des = lqr(&a, &b, &q, r).unwrap();
        assert_eq!(sol.p, des.p);
        wp = wp.max(close_mat(name, &sol.p, &c.get("p").mat4(), 1e-8));
        wk = wk.max(close_vec(name, &des.k, &c.get("k").vec4(), 1e-8));
        let e = eig_dist(&des.eigenvalues, &c.get("eig").eig());
        assert!(e < 1e-8, "{name}: eigenvalues {e:e}");
        we = we.max(e);
        assert!(sol.residual < 1e-9, "{name}: residual {:e}", sol.residual);
        assert!(sol.relative_residual < 1e-14, "{name}: rel. residual {:e}", sol.relative_residual);
        wr = wr.max(sol.residual);
        println!(
            "CARE {name}: P rel {:.1e}, K rel {:.1e}, residual {:.1e} (scipy {:.1e}), rel. residual {:.1e}, {} sign iterations, {} Newton steps",
            rel_mat(&sol.p, &c.get("p").mat4()),
            rel_vec(&des.k, &c.get("k").vec4()),
            sol.residual,
            c.get("scipy_residual_fro").num(),
            sol.relative_residual,
            sol.iterations,
            sol.refinement_steps
        );
    }
    println!("CARE: max rel. error P {wp:.2e}, K {wk:.2e}; eigenvalues {we:.2e}; max residual {wr:.2e}");
}

#[test]
fn dare_and_dlqr_match_solve_discrete_are() {
    let d = data();
    let (mut wp, mut wk, mut we, mut wr) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for c in d.get("dare").arr() {
        let name = c.get("name").str();
        let (a, b, q, r) = (c.get("a").mat4(), c.get("b").vec4(), c.get("q").mat4(), c.get("r").num());
        let sol = dare(&a, &b, &q, r).unwrap();
        let des = dlqr(&a, &b, &q, r).unwrap();
        assert_eq!(sol.p, des.p);
        wp = wp.max(close_mat(name, &sol.p, &c.get("p").mat4(), 1e-8));
        wk = wk.max(close_vec(name, &des.k, &c.get("k").vec4(), 1e-8));
        let e = eig_dist(&des.eigenvalues, &c.get("eig").eig());
        assert!(e < 1e-8, "{name}: eigenvalues {e:e}");
        we = we.max(e);
        assert!(sol.residual < 1e-9, "{name}: residual {:e}", sol.residual);
        assert!(sol.relative_residual < 1e-14, "{name}: rel. residual {:e}", sol.relative_residual);
        wr = wr.max(sol.residual);
        println!(
            "DARE {name}: P rel {:.1e}, K rel {:.1e}, residual {:.1e} (scipy {:.1e}), rel. residual {:.1e}, {} doublings, {} Newton steps",
            rel_mat(&sol.p, &c.get("p").mat4()),
            rel_vec(&des.k, &c.get("k").vec4()),
            sol.residual,
            c.get("scipy_residual_fro").num(),
            sol.relative_residual,
            sol.iterations,
            sol.refinement_steps
        );
    }
    println!("DARE: max rel. error P {wp:.2e}, K {wk:.2e}; eigenvalues {we:.2e}; max residual {wr:.2e}");
}

#[test]
fn place_matches_place_poles() {
    let d = data();
    let mut worst = 0.0f64;
    for c in d.get("place").arr() {
        let (a, b) = (c.get("a").mat4(), c.get("b").vec4());
        let poles = c.get("poles").eig();
        let k = place(&a, &b, poles).unwrap();
        worst = worst.max(close_vec("place", &k, &c.get("k").vec4(), 1e-9));
        // And the requested poles are where they should be.
        let mut cl = a;
        for (row, bi) in cl.iter_mut().zip(b) {
            for (x, kj) in row.iter_mut().zip(k) {
                *x -= bi * kj;
            }
        }
        let e = eig_dist(&eigenvalues(&cl).unwrap(), &poles);
        assert!(e < 1e-8, "closed-loop poles off by {e:e}");
    }
    println!("place: max rel. error K vs scipy.signal.place_poles {worst:.2e}");
}

#[test]
fn eigenvalues_match_numpy() {
    let d = data();
    let mut worst = 0.0f64;
    for c in d.get("eig").arr() {
        let m = c.get("m").mat4();
        let scale = m.as_flattened().iter().fold(0.0f64, |s, x| s.max(x.abs()));
        let e = eig_dist(&eigenvalues(&m).unwrap(), &c.get("eig").eig()) / scale;
        assert!(e < 1e-12, "{}: {e:e}", c.get("name").str());
        worst = worst.max(e);
    }
    println!("eigenvalues: max error / max|m_ij| vs numpy.linalg.eigvals {worst:.2e}");
}
