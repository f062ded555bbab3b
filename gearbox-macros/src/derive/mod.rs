//! The derivation that `grammar.md` describes under *What the macro derives*, per variant:
//! constraints into blocks with independent speeds (`blocks.rs`), springs into a basis of
//! independent deflections (`springs.rs`), the states, and the outputs in the states
//! (`outputs.rs`). The result, a [`Variant`], is everything `expand/` reads; what the
//! derivation finds wrong is recorded as a [`Problem`] for `check.rs` to report.

mod blocks;
pub mod outputs;
mod springs;

use std::collections::HashMap;

use proc_macro2::Span;

use crate::linalg::Coef;
use crate::model::{Element, InertiaTerm, StateRef, Train, TreatedKind, VariantDecl};
use crate::sym::Sym;

/// Bodies joined by constraints: `Ω_b = Σ_j t[b][j]·ν_j` with `ν_j` the speed of `coords[j]`.
pub struct Block {
    /// Members, in body order.
    pub members: Vec<usize>,
    /// The bodies whose speeds are the block's coordinates, in state order.
    pub coords: Vec<usize>,
    /// Each member's speed over the coordinates (dense, `coords.len()` entries).
    pub t: HashMap<usize, Vec<Coef>>,
}

impl Block {
    pub fn dof(&self) -> usize {
        self.coords.len()
    }
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum State {
    /// Coordinate `coord` of block `block`.
    Speed { block: usize, coord: usize },
    /// Deflection of active element `e`.
    Deflection(usize),
    /// Mesh phase of active element `e` (a compliant mesh with an excitation).
    Phase(usize),
    /// The integral torque of governor `g` (N·m).
    Integral(usize),
    /// The filtered measured speed of governor `g`'s derivative (rad/s).
    Filter(usize),
}

/// How a spring's deflection is known.
#[derive(Clone)]
pub enum SpringRole {
    /// It is the state of this index.
    State(usize),
    /// It closes a loop: a combination of deflection states (state index, coefficient).
    Dependent(Vec<(usize, Coef)>),
}

/// One variant, derived.
pub struct Variant {
    pub name: String,
    pub doc: String,
    pub blocks: Vec<Block>,
    /// Block of each body.
    pub block_of: Vec<usize>,
    /// The force elements active in this variant, in order: the train's, then the
    /// treatments'.
    pub elements: Vec<Element>,
    /// Per element: how its deflection is known (springs only).
    pub roles: Vec<Option<SpringRole>>,
    pub inertia_terms: Vec<InertiaTerm>,
    /// The speed coordinates `(block, coordinate)` in their relative state order: the
    /// columns of the deflection rows.
    pub speeds: Vec<(usize, usize)>,
    pub states: Vec<State>,
    /// Output expressions in the state symbols.
    pub outputs: Vec<OutputExpr>,
    /// The switching elements: the train's clutches, brakes and freewheels, the lossy
    /// meshes, then the elements with backlash.
    pub switches: Vec<SwitchRef>,
    pub lossy: Vec<LossyMesh>,
}

/// A switching element of a variant: a clutch, brake or freewheel of the train, or a force
/// element with backlash.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum SwitchRef {
    Friction(usize),
    /// A lossy mesh (index into [`Variant::lossy`]).
    Lossy(usize),
    Backlash(usize),
}

/// A lossy mesh of a variant: its block (one degree of freedom), its gear `a`, the bodies on
/// `a`'s side of it (the mesh cut, the block falls in two), and its efficiencies.
pub struct LossyMesh {
    pub name: String,
    pub block: usize,
    pub a: usize,
    pub side_a: Vec<usize>,
    pub forward: usize,
    pub backward: usize,
}

/// An output: a combination of the states, or an element's transmitted torque.
#[derive(Clone)]
pub enum OutputExpr {
    Linear(Sym),
    Torque { coef: Sym, of: ForceRef },
}

/// A force element of a variant, or a switching element of the train.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum ForceRef {
    Element(usize),
    Switch(usize),
    /// A governor's applied torque.
    Governor(usize),
}

/// What the derivation found wrong, for `check.rs` to report.
pub enum Problem {
    /// A constraint leaves `body` unable to turn (a loop whose ratio product is not 1, two
    /// members of a set held).
    Locked {
        variant: String,
        element: String,
        kind: TreatedKind,
        span: Span,
        body: String,
        loop_of_meshes: bool,
    },
    /// A spring whose ends move as one rigid block: it never deflects.
    RigidSpring {
        variant: String,
        element: String,
        span: Span,
    },
    /// A mistake in a variant's state list.
    StateList { span: Span, message: String },
    /// An output the states do not determine.
    Undetermined {
        variant: String,
        output: String,
        span: Span,
    },
    /// An output names an element that does not exist.
    UnknownElement { name: String, span: Span },
    /// A lossy mesh where the derivation cannot split the torque it transmits.
    Lossy {
        variant: String,
        name: String,
        span: Span,
        why: String,
    },
    /// An output asks for a torque the variant does not have as a force (a rigid mesh's is
    /// eliminated with its constraint).
    NoTorque {
        variant: String,
        name: String,
        span: Span,
    },
}

/// Derive every variant of the train.
pub fn derive(train: &Train) -> Result<Vec<Variant>, Vec<Problem>> {
    let envs = train.sample_envs();
    let mut variants = Vec::new();
    let mut problems = Vec::new();
    for vname in train.variant_names() {
        let decl = train.decls.iter().find(|d| d.name == vname.as_str());
        match derive_variant(train, &envs, &vname, decl) {
            Ok(v) => variants.push(v),
            Err(p) => problems.extend(p),
        }
    }
    if problems.is_empty() {
        Ok(variants)
    } else {
        Err(problems)
    }
}

fn derive_variant(
    train: &Train,
    envs: &[Vec<f64>],
    vname: &str,
    decl: Option<&VariantDecl>,
) -> Result<Variant, Vec<Problem>> {
    let mut rows: Vec<(usize, &[(usize, Sym)])> = Vec::new();
    let mut elements: Vec<Element> = train.elements.clone();
    let mut inertia_terms: Vec<InertiaTerm> = Vec::new();
    let mut lossy_specs = Vec::new();
    for (i, t) in train.treated.iter().enumerate() {
        let c = &t.in_variant(vname).contribution;
        if let Some(l) = c.lossy {
            lossy_specs.push((i, l));
        }
        rows.extend(c.rows.iter().map(|r| (i, r.as_slice())));
        elements.extend(c.elements.iter().cloned());
        inertia_terms.extend(c.inertia_terms.iter().cloned());
    }
    let states_decl = decl.and_then(|d| d.states.as_ref());
    let listed: Vec<(Span, &syn::Ident)> = states_decl
        .map(|(_, refs)| {
            refs.iter()
                .filter_map(|r| match r {
                    StateRef::Speed(id) => Some((id.span(), id)),
                    StateRef::Deflection(_) => None,
                })
                .collect()
        })
        .unwrap_or_default();
    let (blocks, block_of) = blocks::derive(train, envs, vname, &rows, &listed)?;
    let lossy = lossy_meshes(train, vname, &rows, &lossy_specs, &blocks, &block_of)?;

    // Speed states: blocks in order of their first member, coordinates in block order;
    // with a state list, in its order.
    let mut v = Variant {
        name: vname.to_string(),
        doc: decl.map(|d| d.doc.clone()).unwrap_or_default(),
        blocks,
        block_of,
        elements,
        roles: Vec::new(),
        inertia_terms,
        speeds: Vec::new(),
        states: Vec::new(),
        outputs: Vec::new(),
        switches: Vec::new(),
        lossy,
    };
    v.switches = (0..train.switches.len())
        .map(SwitchRef::Friction)
        .chain((0..v.lossy.len()).map(SwitchRef::Lossy))
        .chain(
            v.elements
                .iter()
                .enumerate()
                .filter(|(_, e)| e.play.is_some())
                .map(|(i, _)| SwitchRef::Backlash(i)),
        )
        .collect();
    let all_speeds: Vec<(usize, usize)> = v
        .blocks
        .iter()
        .enumerate()
        .flat_map(|(b, bl)| (0..bl.dof()).map(move |coord| (b, coord)))
        .collect();
    let listed_speeds: Vec<(usize, usize)> = match states_decl {
        Some((_, refs)) => {
            let mut out = Vec::new();
            for r in refs {
                if let StateRef::Speed(id) = r
                    && let Some(s) = v.speed_of_body(train, &id.to_string())
                    && !out.contains(&s)
                {
                    out.push(s);
                }
            }
            out
        }
        None => all_speeds.clone(),
    };
    // A block coordinate a state list leaves out is reported with the deflections.
    let missing_speeds: Vec<(usize, usize)> = all_speeds
        .iter()
        .filter(|s| !listed_speeds.contains(s))
        .copied()
        .collect();
    v.speeds = listed_speeds
        .iter()
        .chain(&missing_speeds)
        .copied()
        .collect();
    let springs = springs::derive(train, envs, &v, states_decl, &missing_speeds)?;

    // The states: as listed, else speeds then deflections.
    v.states = match states_decl {
        Some((_, refs)) => {
            let mut out: Vec<State> = Vec::new();
            for r in refs {
                let s = match r {
                    StateRef::Speed(id) => v
                        .speed_of_body(train, &id.to_string())
                        .map(|(block, coord)| State::Speed { block, coord }),
                    StateRef::Deflection(id) => v
                        .elements
                        .iter()
                        .position(|e| *id == e.name)
                        .map(State::Deflection),
                };
                if let Some(s) = s
                    && !out.contains(&s)
                {
                    out.push(s);
                }
            }
            out
        }
        None => v
            .speeds
            .iter()
            .map(|&(block, coord)| State::Speed { block, coord })
            .chain(springs.order.iter().map(|&e| State::Deflection(e)))
            .collect(),
    };
    // The mesh phases last: an angle is no combination of speeds and deflections.
    for (e, el) in v.elements.iter().enumerate() {
        if el.excitation.is_some() {
            v.states.push(State::Phase(e));
        }
    }
    // The governors' controller states after them: they are no mechanical coordinates.
    for (g, gov) in train.governors.iter().enumerate() {
        v.states.push(State::Integral(g));
        if gov.derivative.is_some() {
            v.states.push(State::Filter(g));
        }
    }
    let mut roles: Vec<Option<SpringRole>> = vec![None; v.elements.len()];
    for &e in &springs.order {
        roles[e] = Some(SpringRole::State(v.deflection_state(e).unwrap_or(0)));
    }
    for (e, combo) in &springs.dependent {
        let terms = combo
            .iter()
            .filter(|(_, c)| !c.is_zero())
            .filter_map(|(m, c)| v.deflection_state(*m).map(|s| (s, c.clone())))
            .collect();
        roles[*e] = Some(SpringRole::Dependent(terms));
    }
    v.roles = roles;
    v.outputs = outputs::derive(train, envs, &v, &springs)?;
    Ok(v)
}

/// The lossy meshes of a variant: each in a block of one degree of freedom, where cutting
/// it splits the block (so the torque it transmits is that side's).
fn lossy_meshes(
    train: &Train,
    vname: &str,
    rows: &[(usize, &[(usize, Sym)])],
    specs: &[(usize, crate::model::LossySpec)],
    blocks: &[Block],
    block_of: &[usize],
) -> Result<Vec<LossyMesh>, Vec<Problem>> {
    let mut out = Vec::new();
    let mut problems = Vec::new();
    for &(ti, spec) in specs {
        let t = &train.treated[ti];
        let problem = |why: String| Problem::Lossy {
            variant: vname.to_string(),
            name: t.name.to_string(),
            span: t.span,
            why,
        };
        let block = block_of[spec.a];
        if blocks[block].dof() != 1 {
            problems.push(problem(format!(
                "it is in a block with {} degrees of freedom (a planetary set or a differential); a lossy mesh joins gears of a one-degree-of-freedom train",
                blocks[block].dof()
            )));
            continue;
        }
        if out.iter().any(|l: &LossyMesh| l.block == block) {
            problems.push(problem(
                "a second lossy mesh in one rigid cluster: give each cluster one lossy mesh (the others `rigid`)".into(),
            ));
            continue;
        }
        // The bodies reachable from `a` without this mesh.
        let mut side = vec![spec.a];
        let mut grew = true;
        while grew {
            grew = false;
            for (k, r) in rows {
                if *k == ti || !r.iter().any(|(b, _)| side.contains(b)) {
                    continue;
                }
                for (b, _) in r.iter() {
                    if !side.contains(b) {
                        side.push(*b);
                        grew = true;
                    }
                }
            }
        }
        if side.contains(&spec.b) {
            problems.push(problem(
                "it closes a loop of rigid meshes, so the torque it transmits is not fixed by one side of it".into(),
            ));
            continue;
        }
        side.sort();
        out.push(LossyMesh {
            name: t.name.to_string(),
            block,
            a: spec.a,
            side_a: side,
            forward: spec.forward,
            backward: spec.backward,
        });
    }
    if problems.is_empty() {
        Ok(out)
    } else {
        Err(problems)
    }
}

impl Variant {
    /// Index of the switching element that is force element `e`'s backlash, if any.
    pub fn backlash_switch(&self, e: usize) -> Option<usize> {
        self.switches
            .iter()
            .position(|s| *s == SwitchRef::Backlash(e))
    }

    /// State index of coordinate `coord` of block `block`.
    pub fn speed_state(&self, block: usize, coord: usize) -> usize {
        self.states
            .iter()
            .position(|s| *s == State::Speed { block, coord })
            .unwrap_or(0)
    }

    /// The coordinate `(block, coord)` that is the speed of the named body, if any.
    pub fn speed_of_body(&self, train: &Train, name: &str) -> Option<(usize, usize)> {
        let b = crate::resolve::body_index(train, name)?;
        let block = self.block_of[b];
        let coord = self.blocks[block].coords.iter().position(|&c| c == b)?;
        Some((block, coord))
    }

    /// Column of coordinate `(block, coord)` in the deflection rows.
    pub fn speed_column(&self, block: usize, coord: usize) -> usize {
        self.speeds
            .iter()
            .position(|&s| s == (block, coord))
            .unwrap_or(0)
    }

    /// State index of the deflection of element `e`, if it is a state.
    pub fn deflection_state(&self, e: usize) -> Option<usize> {
        self.states.iter().position(|s| *s == State::Deflection(e))
    }

    /// The symbol of `t[b][coord]`: a number when it is one, else `rho_b` (one-DOF block) or
    /// `rho_b_c` (`c` the coordinate's body).
    pub fn rho(&self, train: &Train, b: usize, coord: usize) -> Sym {
        let bl = &self.blocks[self.block_of[b]];
        let c = &bl.t[&b][coord];
        if let Sym::Num(_) = c.sym {
            return c.sym.clone();
        }
        let n = train.body_name(b);
        if bl.dof() == 1 {
            Sym::name(format!("__rho_{n}"), format!("rho_{n}"))
        } else {
            let cn = train.body_name(bl.coords[coord]);
            Sym::name(format!("__rho_{n}__{cn}"), format!("rho_{n}_{cn}"))
        }
    }

    /// A direction over bodies in the speed states: `(state, coefficient)` grouped by state
    /// in order of first appearance.
    pub fn in_states(&self, train: &Train, w: &[(usize, Sym)]) -> Vec<(usize, Sym)> {
        let mut out: Vec<(usize, Vec<Sym>)> = Vec::new();
        for (b, coef) in w {
            let block = self.block_of[*b];
            for coord in 0..self.blocks[block].dof() {
                if self.blocks[block].t[b][coord].is_zero() {
                    continue;
                }
                let s = self.speed_state(block, coord);
                let term = Sym::mul2(coef.clone(), self.rho(train, *b, coord));
                match out.iter_mut().find(|(k, _)| *k == s) {
                    Some((_, t)) => t.push(term),
                    None => out.push((s, vec![term])),
                }
            }
        }
        out.into_iter().map(|(s, t)| (s, Sym::sum(t))).collect()
    }

    /// The same direction with numbers (for ranks and zero tests), over the speed columns
    /// ([`speed_column`](Self::speed_column)).
    pub fn in_states_coef(
        &self,
        train: &Train,
        envs: &[Vec<f64>],
        w: &[(usize, Sym)],
    ) -> crate::linalg::Row {
        let mut out = crate::linalg::Row::new();
        for (b, coef) in w {
            let block = self.block_of[*b];
            let k = Coef::of(coef.clone(), envs);
            for coord in 0..self.blocks[block].dof() {
                let t = &self.blocks[block].t[b][coord];
                if t.is_zero() {
                    continue;
                }
                let t = t.renamed(self.rho(train, *b, coord));
                let s = self.speed_column(block, coord);
                let term = k.mul(&t);
                let sum = match out.get(&s) {
                    Some(old) => old.add(&term),
                    None => term,
                };
                out.insert(s, sum);
            }
        }
        out.retain(|_, c| !c.is_zero());
        out
    }
}
