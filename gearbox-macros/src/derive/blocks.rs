//! Constraint blocks (grammar.md, *What the macro derives*, **Blocks**): bodies joined by
//! constraint rows `Σ gᵢ Ωᵢ = 0` form a block; its degrees of freedom are the body count
//! less the rows' rank; its coordinates are the speeds of the bodies the variant's state
//! list names, completed greedily in body order (declared bodies before generated ones);
//! every member's speed is then a combination of the coordinates, `Ω = T ν`, by elimination
//! in the order the user reads: a row with one unknown speed is solved first (a gear pair:
//! `ρ = r_a/r_b`), rows left with several unknowns by Gaussian elimination.
//!
//! Ranks are taken with the numbers of every check sample; a row that adds nothing is
//! redundant (a loop of meshes whose ratio product is 1) and accepted; a row that leaves a
//! body unable to turn is a [`Problem::Locked`] at the element it comes from.

use std::collections::HashMap;

use proc_macro2::Span;

use super::{Block, Problem};
use crate::linalg::{Coef, Row, axpy};
use crate::model::{SAMPLES, Train, TreatedKind};
use crate::sym::Sym;

/// Union-find with path halving.
struct UnionFind(Vec<usize>);
impl UnionFind {
    fn new(n: usize) -> Self {
        UnionFind((0..n).collect())
    }
    fn find(&mut self, mut i: usize) -> usize {
        while self.0[i] != i {
            self.0[i] = self.0[self.0[i]];
            i = self.0[i];
        }
        i
    }
    fn union(&mut self, a: usize, b: usize) {
        let (a, b) = (self.find(a), self.find(b));
        if a != b {
            self.0[b.max(a)] = a.min(b);
        }
    }
}

/// Numeric rank of `rows` (dense, `n` columns) by Gaussian elimination with partial
/// pivoting; an entry below `1e-9` of its row's largest counts as zero.
fn rank(rows: &[Vec<f64>], n: usize) -> usize {
    let mut m: Vec<Vec<f64>> = rows.to_vec();
    let mut scale: Vec<f64> = m
        .iter()
        .map(|r| r.iter().fold(0.0f64, |a, v| a.max(v.abs())))
        .collect();
    let mut r = 0;
    for c in 0..n {
        let Some(p) = (r..m.len())
            .filter(|&i| m[i][c].abs() > 1e-9 * scale[i].max(1e-300))
            .max_by(|&a, &b| (m[a][c].abs() / scale[a]).total_cmp(&(m[b][c].abs() / scale[b])))
        else {
            continue;
        };
        m.swap(r, p);
        scale.swap(r, p);
        let pr = m[r].clone();
        for row in m.iter_mut().skip(r + 1) {
            let f = row[c] / pr[c];
            if f != 0.0 {
                for (x, y) in row.iter_mut().zip(&pr) {
                    *x -= f * y;
                }
            }
        }
        r += 1;
        if r == m.len() {
            break;
        }
    }
    r
}

/// The largest rank over the samples: the generic rank (a rank that drops at one sample
/// only is a coincidence of that sample's numbers).
fn rank_all(rows: &[&[[f64; SAMPLES]]], n: usize) -> usize {
    (0..SAMPLES)
        .map(|s| {
            let m: Vec<Vec<f64>> = rows
                .iter()
                .map(|r| r.iter().map(|v| v[s]).collect())
                .collect();
            rank(&m, n)
        })
        .max()
        .unwrap_or(0)
}

/// A unit row over `n` columns at column `c`.
fn unit(n: usize, c: usize) -> Vec<[f64; SAMPLES]> {
    (0..n)
        .map(|i| [if i == c { 1.0 } else { 0.0 }; SAMPLES])
        .collect()
}

pub(super) fn derive(
    train: &Train,
    envs: &[Vec<f64>],
    vname: &str,
    rows: &[(usize, &[(usize, Sym)])],
    speeds: &[(Span, &syn::Ident)],
) -> Result<(Vec<Block>, Vec<usize>), Vec<Problem>> {
    let nb = train.bodies.len();
    let mut dsu = UnionFind::new(nb);
    for (_, r) in rows {
        for w in r.windows(2) {
            dsu.union(w[0].0, w[1].0);
        }
    }
    let mut roots: Vec<usize> = Vec::new();
    let mut block_of = vec![0; nb];
    for (b, slot) in block_of.iter_mut().enumerate() {
        let r = dsu.find(b);
        *slot = match roots.iter().position(|&x| x == r) {
            Some(i) => i,
            None => {
                roots.push(r);
                roots.len() - 1
            }
        };
    }
    let mut problems = Vec::new();
    let mut blocks = Vec::new();
    for bi in 0..roots.len() {
        let members: Vec<usize> = (0..nb).filter(|&b| block_of[b] == bi).collect();
        let my_rows: Vec<(usize, &[(usize, Sym)])> = rows
            .iter()
            .filter(|(_, r)| r.first().is_some_and(|(b, _)| block_of[*b] == bi))
            .copied()
            .collect();
        match block(train, envs, vname, &members, &my_rows, speeds) {
            Ok(b) => blocks.push(b),
            Err(p) => problems.extend(p),
        }
    }
    if problems.is_empty() {
        Ok((blocks, block_of))
    } else {
        Err(problems)
    }
}

fn block(
    train: &Train,
    envs: &[Vec<f64>],
    vname: &str,
    members: &[usize],
    rows: &[(usize, &[(usize, Sym)])],
    speeds: &[(Span, &syn::Ident)],
) -> Result<Block, Vec<Problem>> {
    let n = members.len();
    let col: HashMap<usize, usize> = members.iter().enumerate().map(|(i, &b)| (b, i)).collect();
    // Symbolic rows over the members, and their numbers.
    let sym_rows: Vec<Vec<(usize, Coef)>> = rows
        .iter()
        .map(|(_, r)| {
            r.iter()
                .map(|(b, s)| (col[b], Coef::of(s.clone(), envs)))
                .collect()
        })
        .collect();
    let num_rows: Vec<Vec<[f64; SAMPLES]>> = sym_rows
        .iter()
        .map(|r| {
            let mut d = vec![[0.0; SAMPLES]; n];
            for (c, k) in r {
                for (x, v) in d[*c].iter_mut().zip(k.val) {
                    *x += v;
                }
            }
            d
        })
        .collect();
    let refs: Vec<&[[f64; SAMPLES]]> = num_rows.iter().map(|r| r.as_slice()).collect();
    let r_all = rank_all(&refs, n);
    let dof = n - r_all;

    // A body whose speed the rows fix at zero: reported at the first row that fixes it.
    let mut problems = Vec::new();
    for (i, &b) in members.iter().enumerate() {
        let e = unit(n, i);
        let mut with: Vec<&[[f64; SAMPLES]]> = refs.clone();
        with.push(&e);
        if rank_all(&with, n) > r_all {
            continue;
        }
        let culprit = (0..rows.len())
            .find(|&k| {
                let mut upto: Vec<&[[f64; SAMPLES]]> = refs[..=k].to_vec();
                let r0 = rank_all(&upto, n);
                upto.push(&e);
                rank_all(&upto, n) == r0
            })
            .unwrap_or(rows.len() - 1);
        let t = &train.treated[rows[culprit].0];
        problems.push(Problem::Locked {
            variant: vname.to_string(),
            element: t.name.to_string(),
            kind: t.kind,
            span: t.span,
            body: train.body_name(b),
            loop_of_meshes: t.kind == TreatedKind::Mesh,
        });
        // One report per element is enough.
        break;
    }
    if !problems.is_empty() {
        return Err(problems);
    }

    // Coordinates: the listed speeds of this block, then greedily in body order.
    let mut coords: Vec<usize> = Vec::new();
    let mut chosen_rows: Vec<Vec<[f64; SAMPLES]>> = Vec::new();
    let independent = |chosen: &[Vec<[f64; SAMPLES]>], e: &Vec<[f64; SAMPLES]>| {
        let mut with: Vec<&[[f64; SAMPLES]]> = refs.clone();
        with.extend(chosen.iter().map(|r| r.as_slice()));
        let r0 = rank_all(&with, n);
        with.push(e);
        rank_all(&with, n) > r0
    };
    for (span, id) in speeds {
        let Some(&b) = members.iter().find(|&&b| train.bodies[b].name == **id) else {
            continue;
        };
        let e = unit(n, col[&b]);
        if coords.contains(&b) {
            continue;
        }
        if coords.len() == dof || !independent(&chosen_rows, &e) {
            let message = if dof == 1 {
                format!(
                    "`speed({id})` and `speed({})` are the same state in variant `{vname}`: the two bodies are joined by rigid meshes",
                    train.body_name(coords[0])
                )
            } else {
                let others: Vec<String> = coords
                    .iter()
                    .map(|&c| format!("`speed({})`", train.body_name(c)))
                    .collect();
                format!(
                    "`speed({id})` is determined by {} in variant `{vname}`: the bodies are joined by constraints with {dof} degrees of freedom",
                    others.join(" and ")
                )
            };
            problems.push(Problem::StateList {
                span: *span,
                message,
            });
            continue;
        }
        coords.push(b);
        chosen_rows.push(e);
    }
    let mut order: Vec<usize> = members.to_vec();
    order.sort_by_key(|&b| (train.bodies[b].generated, b));
    for b in order {
        if coords.len() == dof {
            break;
        }
        if coords.contains(&b) {
            continue;
        }
        let e = unit(n, col[&b]);
        if independent(&chosen_rows, &e) {
            coords.push(b);
            chosen_rows.push(e);
        }
    }
    if !problems.is_empty() {
        return Err(problems);
    }
    let t = eliminate(members, &coords, &sym_rows, &col);
    Ok(Block {
        members: members.to_vec(),
        coords,
        t,
    })
}

/// Every member's speed over the coordinates: rows with one unknown first (in order,
/// repeatedly), then Gaussian elimination on what is left, then back substitution.
fn eliminate(
    members: &[usize],
    coords: &[usize],
    rows: &[Vec<(usize, Coef)>],
    col: &HashMap<usize, usize>,
) -> HashMap<usize, Vec<Coef>> {
    let k = coords.len();
    // Columns: coordinate j is column j, the speed of member i (unknown) is column k + i.
    let coord_of: HashMap<usize, usize> = coords
        .iter()
        .enumerate()
        .map(|(j, &b)| (col[&b], j))
        .collect();
    let mut work: Vec<Option<Row>> = rows
        .iter()
        .map(|r| {
            let mut row = Row::new();
            for (c, v) in r {
                let key = coord_of.get(c).copied().unwrap_or(k + c);
                let one = Row::from([(key, v.clone())]);
                axpy(&mut row, &Coef::one(), &one);
            }
            Some(row)
        })
        .collect();
    // Solved unknowns, in solving order, each as a row over columns.
    let mut solved: Vec<(usize, Row)> = Vec::new();
    let unknowns = |r: &Row| r.keys().filter(|&&c| c >= k).count();
    loop {
        let mut progress = false;
        for i in 0..work.len() {
            let Some(r) = &work[i] else { continue };
            match unknowns(r) {
                0 => {
                    work[i] = None;
                }
                1 => {
                    let r = work[i].take().unwrap_or_default();
                    solve_for(&mut work, &mut solved, r, k);
                    progress = true;
                }
                _ => {}
            }
        }
        if progress {
            continue;
        }
        // Several unknowns in every row left: eliminate one from the first such row.
        let Some(i) = work.iter().position(|r| r.is_some()) else {
            break;
        };
        let r = work[i].take().unwrap_or_default();
        solve_for(&mut work, &mut solved, r, k);
    }
    // Back substitution, last solved first.
    let mut known: HashMap<usize, Row> = HashMap::new();
    for (u, mut expr) in solved.into_iter().rev() {
        let later: Vec<usize> = expr.keys().copied().filter(|&c| c >= k).collect();
        for c in later {
            let Some(coef) = expr.remove(&c) else {
                continue;
            };
            if let Some(sub) = known.get(&c) {
                substitute(&mut expr, &coef, &sub.clone());
            }
        }
        known.insert(u, expr);
    }
    let mut t = HashMap::new();
    for (i, &b) in members.iter().enumerate() {
        let row: Vec<Coef> = match coord_of.get(&i) {
            Some(&j) => (0..k)
                .map(|c| Coef::num(if c == j { 1.0 } else { 0.0 }))
                .collect(),
            None => {
                let expr = known.get(&(k + i)).cloned().unwrap_or_default();
                (0..k)
                    .map(|c| expr.get(&c).cloned().unwrap_or_else(|| Coef::num(0.0)))
                    .collect()
            }
        };
        t.insert(b, row);
    }
    t
}

/// `into += coef·expr`, each product written ratio first (`ρ·r`, so a train of gear pairs
/// reads `r_1*r_2/(r_3*r_4)` in the order of its meshes).
fn substitute(into: &mut Row, coef: &Coef, expr: &Row) {
    for (c, v) in expr {
        let term = v.mul(coef);
        let sum = match into.get(c) {
            Some(old) => old.add(&term),
            None => term,
        };
        if sum.is_zero() {
            into.remove(c);
        } else {
            into.insert(*c, sum);
        }
    }
}

/// Solve `r = 0` for its first unknown column `u`: `Ω_u = −(r − g_u·Ω_u)/g_u`, substituted
/// into the rows still to do.
fn solve_for(work: &mut [Option<Row>], solved: &mut Vec<(usize, Row)>, mut r: Row, k: usize) {
    let Some(&u) = r.keys().find(|&&c| c >= k) else {
        return;
    };
    let g = r.remove(&u).unwrap_or_else(Coef::one);
    let minus_inv = Coef::num(-1.0).div(&g);
    let expr: Row = r.iter().map(|(c, v)| (*c, v.mul(&minus_inv))).collect();
    for w in work.iter_mut().flatten() {
        if let Some(coef) = w.remove(&u) {
            substitute(w, &coef, &expr);
        }
    }
    solved.push((u, expr));
}
