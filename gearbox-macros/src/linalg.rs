//! Linear algebra on symbolic coefficients that carry their numbers.
//!
//! The derivation eliminates constraints and finds independent deflections with
//! coefficients that are expressions of the parameters (`r3/r2`). Each coefficient is a
//! [`Coef`]: its symbolic form, for the generated code and the equations, and its value at
//! every check sample, which decides what is zero (a pivot, a redundant row) and folds
//! coefficients that are the same number at every sample (`ρ·(1/ρ)` is `1`).
//!
//! [`Basis`] is incremental Gaussian elimination on sparse rows in row-echelon form: rows
//! are reduced in insertion order, so a chain of springs (each row touching the next
//! column) is reduced in time linear in its length.

use std::cmp::Reverse;
use std::collections::{BTreeMap, BinaryHeap, HashMap};

use crate::model::SAMPLES;
use crate::sym::Sym;

/// Relative size below which a combination counts as zero.
const ZERO_REL: f64 = 1e-9;

/// A coefficient: its symbol, its value at each sample, and the magnitude of what it was
/// computed from (the scale of the zero test).
#[derive(Clone, Debug)]
pub struct Coef {
    pub sym: Sym,
    pub val: [f64; SAMPLES],
    mag: [f64; SAMPLES],
}

impl Coef {
    /// A symbol evaluated in the sample environments (NaN where it cannot be evaluated).
    pub fn of(sym: Sym, envs: &[Vec<f64>]) -> Coef {
        let mut val = [f64::NAN; SAMPLES];
        for (s, env) in envs.iter().enumerate().take(SAMPLES) {
            val[s] = sym.eval(env).unwrap_or(f64::NAN);
        }
        Coef {
            sym,
            mag: val.map(f64::abs),
            val,
        }
    }

    /// The same numbers under another symbol (a ratio's name in place of its expression).
    pub fn renamed(&self, sym: Sym) -> Coef {
        Coef {
            sym,
            val: self.val,
            mag: self.mag,
        }
    }

    pub fn num(v: f64) -> Coef {
        Coef {
            sym: Sym::Num(v),
            val: [v; SAMPLES],
            mag: [v.abs(); SAMPLES],
        }
    }

    pub fn one() -> Coef {
        Coef::num(1.0)
    }

    /// Zero at every sample, relative to what it was computed from.
    pub fn is_zero(&self) -> bool {
        (0..SAMPLES).all(|s| self.val[s].abs() <= ZERO_REL * self.mag[s] || self.val[s] == 0.0)
    }

    /// The same number at every sample: that number (rounded to an integer when it is one).
    fn folded(mut self) -> Coef {
        if self.is_zero() {
            return Coef {
                sym: Sym::zero(),
                val: [0.0; SAMPLES],
                mag: self.mag,
            };
        }
        let v0 = self.val[0];
        if !v0.is_finite() || matches!(self.sym, Sym::Num(_)) {
            return self;
        }
        let scale = self.val.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if self.val.iter().all(|v| (v - v0).abs() <= 1e-12 * scale) {
            let r = v0.round();
            let v = if (v0 - r).abs() <= 1e-12 * scale {
                r
            } else {
                v0
            };
            self.sym = Sym::Num(v);
            self.val = [v; SAMPLES];
        }
        self
    }

    pub fn mul(&self, o: &Coef) -> Coef {
        Coef {
            sym: Sym::mul2(self.sym.clone(), o.sym.clone()),
            val: std::array::from_fn(|s| self.val[s] * o.val[s]),
            mag: std::array::from_fn(|s| self.mag[s] * o.mag[s]),
        }
        .folded()
    }

    pub fn div(&self, o: &Coef) -> Coef {
        Coef {
            sym: Sym::div(self.sym.clone(), o.sym.clone()),
            val: std::array::from_fn(|s| self.val[s] / o.val[s]),
            mag: std::array::from_fn(|s| self.mag[s] / o.val[s].abs()),
        }
        .folded()
    }

    pub fn add(&self, o: &Coef) -> Coef {
        Coef {
            sym: Sym::sum(vec![self.sym.clone(), o.sym.clone()]),
            val: std::array::from_fn(|s| self.val[s] + o.val[s]),
            mag: std::array::from_fn(|s| self.mag[s].max(o.mag[s])),
        }
        .folded()
    }

    pub fn neg(&self) -> Coef {
        Coef {
            sym: Sym::neg(self.sym.clone()),
            val: self.val.map(|v| -v),
            mag: self.mag,
        }
    }
}

/// A sparse linear form: coefficient of each column.
pub type Row = BTreeMap<usize, Coef>;

/// `into += k·from`, dropping entries that cancel.
pub fn axpy(into: &mut Row, k: &Coef, from: &Row) {
    for (c, v) in from {
        let term = k.mul(v);
        match into.get(c) {
            Some(old) => {
                let s = old.add(&term);
                if s.is_zero() {
                    into.remove(c);
                } else {
                    into.insert(*c, s);
                }
            }
            None if !term.is_zero() => {
                into.insert(*c, term);
            }
            None => {}
        }
    }
}

struct Stored {
    pivot: usize,
    row: Row,
    /// The stored row as a combination of the members (their ids).
    combo: Row,
}

/// Independent rows, kept in row-echelon form in the order they were inserted.
#[derive(Default)]
pub struct Basis {
    rows: Vec<Stored>,
    /// Stored row whose pivot is this column.
    pivot_row: HashMap<usize, usize>,
}

/// A row reduced against a [`Basis`]: what is left, and the combination of members
/// subtracted (`row = Σ combo·member + rest`).
pub struct Reduced {
    pub rest: Row,
    pub combo: Row,
}

impl Basis {
    pub fn new() -> Basis {
        Basis::default()
    }

    /// Reduce `row` by the stored rows, in insertion order (each stored row is zero at the
    /// pivots of the rows stored before it, so one ordered pass suffices).
    pub fn reduce(&self, row: &Row) -> Reduced {
        let mut rest = row.clone();
        let mut combo = Row::new();
        let mut heap: BinaryHeap<Reverse<usize>> = rest
            .keys()
            .filter_map(|c| self.pivot_row.get(c).map(|&r| Reverse(r)))
            .collect();
        let mut done: Option<usize> = None;
        while let Some(Reverse(r)) = heap.pop() {
            if done.is_some_and(|d| r <= d) {
                continue;
            }
            done = Some(r);
            let st = &self.rows[r];
            let Some(v) = rest.get(&st.pivot) else {
                continue;
            };
            let beta = v.div(&st.row[&st.pivot]);
            axpy(&mut rest, &beta.neg(), &st.row);
            rest.remove(&st.pivot);
            axpy(&mut combo, &beta, &st.combo);
            for c in st.row.keys() {
                if let Some(&r2) = self.pivot_row.get(c)
                    && r2 > r
                    && rest.contains_key(c)
                {
                    heap.push(Reverse(r2));
                }
            }
        }
        Reduced { rest, combo }
    }

    /// Insert member `id` with `row`: `Ok(())` when it is independent of the members so far,
    /// else `Err(combination)` with `row = Σ combination·member`.
    pub fn insert(&mut self, id: usize, row: &Row) -> Result<(), Row> {
        let Reduced { rest, mut combo } = self.reduce(row);
        if rest.is_empty() {
            return Err(combo);
        }
        // Pivot: the first column left (columns follow the declaration order, so a chain of
        // springs declared end to end never fills in).
        let pivot = *rest.keys().next().expect("non-empty");
        // The stored row is `row − combo·members` = `member_id − combo·members`.
        combo = combo.into_iter().map(|(k, v)| (k, v.neg())).collect();
        combo.insert(id, Coef::one());
        self.pivot_row.insert(pivot, self.rows.len());
        self.rows.push(Stored {
            pivot,
            row: rest,
            combo,
        });
        Ok(())
    }

    #[cfg(test)]
    pub fn rank(&self) -> usize {
        self.rows.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(entries: &[(usize, f64)]) -> Row {
        entries.iter().map(|&(c, v)| (c, Coef::num(v))).collect()
    }

    #[test]
    fn independent_and_dependent_rows() {
        let mut b = Basis::new();
        // Two shafts in series from a hub (0) to a tip (2), and one in parallel to both.
        assert!(b.insert(0, &row(&[(0, 1.0), (1, -1.0)])).is_ok());
        assert!(b.insert(1, &row(&[(1, 1.0), (2, -1.0)])).is_ok());
        let combo = b.insert(2, &row(&[(0, 1.0), (2, -1.0)])).unwrap_err();
        assert_eq!(combo.len(), 2);
        assert_eq!(combo[&0].val[0], 1.0);
        assert_eq!(combo[&1].val[0], 1.0);
        assert!(matches!(combo[&0].sym, Sym::Num(v) if v == 1.0));
        assert_eq!(b.rank(), 2);
    }

    #[test]
    fn a_chain_reduces_in_one_pass() {
        let mut b = Basis::new();
        let n = 300;
        for k in 0..n {
            assert!(b.insert(k, &row(&[(k, 1.0), (k + 1, -1.0)])).is_ok());
        }
        // The angle difference of the ends is the sum of all deflections.
        let r = b.reduce(&row(&[(0, 1.0), (n, -1.0)]));
        assert!(r.rest.is_empty());
        assert_eq!(r.combo.len(), n);
        assert!(
            r.combo
                .values()
                .all(|c| matches!(c.sym, Sym::Num(v) if v == 1.0))
        );
        // An absolute angle of a free chain is not determined.
        assert!(!b.reduce(&row(&[(0, 1.0)])).rest.is_empty());
    }

    #[test]
    fn symbolic_coefficients_fold_when_constant() {
        let envs: Vec<Vec<f64>> = (0..SAMPLES).map(|s| vec![1.0 + s as f64]).collect();
        let a = Coef::of(Sym::valued("a", "a", 0), &envs);
        let one = a.div(&a);
        assert!(matches!(one.sym, Sym::Num(v) if v == 1.0));
        assert!(a.add(&a.neg()).is_zero());
        assert!(!a.is_zero());
    }
}
