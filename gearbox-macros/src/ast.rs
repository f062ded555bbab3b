//! Syntax of a `gear_train!` declaration: a typed view of the tokens, spans kept.
//!
//! Only syntax is checked here (the parser is `parse/`). Names are resolved in
//! `resolve/`; a slip of punctuation is reported and read as meant, a statement that does
//! not parse is recorded and skipped, so the other statements are still checked and every
//! mistake is reported in one build, once.

use std::collections::HashSet;

use proc_macro2::{Span, TokenStream};
use syn::{Expr, ExprClosure, Ident, Visibility};

pub mod kw {
    syn::custom_keyword!(train);
    syn::custom_keyword!(param);
    syn::custom_keyword!(input);
    syn::custom_keyword!(body);
    syn::custom_keyword!(shaft);
    syn::custom_keyword!(damper);
    syn::custom_keyword!(mesh);
    syn::custom_keyword!(friction);
    syn::custom_keyword!(torque);
    syn::custom_keyword!(output);
    syn::custom_keyword!(variant);
    syn::custom_keyword!(states);
    syn::custom_keyword!(speed);
    syn::custom_keyword!(deflection);
    syn::custom_keyword!(external);
    syn::custom_keyword!(internal);
    syn::custom_keyword!(chain);
    syn::custom_keyword!(planetary);
    syn::custom_keyword!(differential);
    syn::custom_keyword!(on);
    syn::custom_keyword!(clutch);
    syn::custom_keyword!(brake);
    syn::custom_keyword!(freewheel);
    syn::custom_keyword!(governor);
}

/// The whole macro input: `$crate; <docs> <vis> train NAME { items }`.
pub struct Input {
    /// Path to gearbox-core as the `macro_rules!` wrapper passed it (`$crate`).
    pub krate: TokenStream,
    pub train: Train,
}

pub struct Train {
    pub docs: Vec<String>,
    pub vis: Visibility,
    pub name: Ident,
    pub items: Vec<Item>,
    /// Syntax errors, in source order: slips the parser read as meant, and statements that
    /// did not parse (skipped).
    pub errors: Vec<syn::Error>,
    /// What the skipped statements would have declared.
    pub broken: Broken,
}

/// What the statements that did not parse would have declared, read from their first tokens
/// (`KEYWORD NAME`), so that resolution reports no follow-on errors about them: a use of
/// such a name is not "undeclared", and a train whose broken statement may have been its
/// torque is not "driven by nothing".
#[derive(Default)]
pub struct Broken {
    /// Names of broken items (for a `torque`, its input).
    pub names: HashSet<String>,
    /// `NAME_` of broken chains and gear sets, which generate `NAME_…` bodies and elements.
    pub prefixes: Vec<String>,
    /// Keywords of the broken items; `"?"` for one whose keyword is not known.
    pub kinds: HashSet<&'static str>,
}

impl Broken {
    /// Whether a broken statement may have declared `name`.
    pub fn declares(&self, name: &str) -> bool {
        self.names.contains(name) || self.prefixes.iter().any(|p| name.starts_with(p.as_str()))
    }

    /// Whether a broken statement may have been an item of one of these kinds.
    pub fn may_be(&self, kinds: &[&str]) -> bool {
        self.kinds.contains("?") || kinds.iter().any(|k| self.kinds.contains(k))
    }
}

/// `key: value` pairs of an element, e.g. `{ stiffness: k1, damping: c1 }`.
#[derive(Clone)]
pub struct Field {
    pub key: Ident,
    pub value: Expr,
    /// Set on the copies of one field of a `chain` (see `chain.rs`): all copies are the same
    /// value, so it is checked, reported on and bound once.
    pub shared: Option<Shared>,
}

/// One value shared by the copies a `chain` makes of a field.
#[derive(Clone)]
pub struct Shared {
    pub id: usize,
    /// What the value is, for messages (`inertia of each lump of chain `shaft``).
    pub role: String,
}

#[derive(Clone)]
pub struct Fields {
    pub brace: Span,
    pub fields: Vec<Field>,
}

pub struct Param {
    pub docs: Vec<String>,
    pub name: Ident,
    pub default: Expr,
}

pub struct InputDecl {
    pub name: Ident,
}

pub struct Body {
    pub name: Ident,
    pub fields: Fields,
}

/// Kind of a two-ended element written `KIND [NAME:] a -> b { fields }`.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum LinkKind {
    Shaft,
    Damper,
}

pub struct Link {
    pub kind: LinkKind,
    pub kw: Span,
    pub name: Option<Ident>,
    pub a: Ident,
    pub b: Ident,
    pub fields: Fields,
}

/// `chain NAME[N = n]: a -> b { inertia: J, stiffness: k, damping: c }`: `n` lumped
/// inertias in series (unrolled into bodies and shafts by `chain.rs`).
pub struct Chain {
    pub kw: Span,
    pub name: Ident,
    /// The name bound to the count in the chain's expressions (`N` in `[N = 50]`).
    pub binder: Option<Ident>,
    /// The count as written: it must be an integer literal.
    pub count: Expr,
    /// Ends: a body, `ground`, or `free`.
    pub a: Ident,
    pub b: Ident,
    pub fields: Fields,
}

pub struct Treatment {
    pub kind: Ident,
    pub fields: Option<Fields>,
}

pub struct Mesh {
    pub kw: Span,
    pub name: Ident,
    pub a: Ident,
    pub ra: Expr,
    pub b: Ident,
    pub rb: Expr,
    /// `external` (angles in one fixed frame, the gears turn opposite ways) or `internal`.
    pub sign: Option<Ident>,
    /// `on HOUSING`: the body carrying both gear axes (a gearbox housing on a flexible
    /// mount, a planet carrier); `None` for axes fixed in the frame.
    pub carrier: Option<Ident>,
    /// Properties of the mesh itself (`teeth: ZA -> ZB`), beside its treatments.
    pub fields: Vec<Field>,
    pub treatments: Vec<Treatment>,
}

/// Which kind of gear set a [`GearSet`] is.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum SetKind {
    Planetary,
    Differential,
}

/// `planetary NAME { sun: S(r_s), ring: R(r_r), carrier: C, planets: 3, … , rigid,
/// compliant { … } }` or `differential NAME { case: C, left: L, right: R, open, locked }`:
/// properties (`key: value`) and treatments (a name with optional properties), in any order.
pub struct GearSet {
    pub kind: SetKind,
    pub kw: Span,
    pub name: Ident,
    pub brace: Span,
    pub fields: Vec<Field>,
    pub treatments: Vec<Treatment>,
}

/// Which switching friction element a [`Switch`] is.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum SwitchDeclKind {
    Clutch,
    Brake,
    Freewheel,
}

/// `clutch NAME: A -> B { kinetic: …, static: … }`, `brake NAME: A { … }`,
/// `freewheel NAME: A -> B [{ … }]`.
pub struct Switch {
    pub kind: SwitchDeclKind,
    pub name: Ident,
    pub a: Ident,
    pub b: Option<Ident>,
    pub fields: Option<Fields>,
}

/// `governor NAME: BODY { reference: R, kp: KP, ki: KI, … }`: a PI(D) speed controller
/// that sets a torque on `BODY` (resolved in `resolve/governors.rs`).
pub struct Governor {
    pub name: Ident,
    pub body: Ident,
    pub fields: Fields,
}

pub struct Friction {
    pub kw: Span,
    pub name: Option<Ident>,
    pub a: Ident,
    pub b: Option<Ident>,
    pub law: ExprClosure,
}

pub struct Torque {
    pub input: Ident,
    pub body: Ident,
}

pub struct Output {
    pub name: Ident,
    pub expr: Expr,
}

pub enum StateRef {
    Speed(Ident),
    Deflection(Ident),
}

pub struct VariantDecl {
    pub docs: Vec<String>,
    pub name: Ident,
    pub states: Option<(Span, Vec<StateRef>)>,
}

#[allow(clippy::large_enum_variant)] // parsed once, never moved in bulk
pub enum Item {
    Param(Param),
    Input(InputDecl),
    Body(Body),
    Link(Link),
    Mesh(Mesh),
    Friction(Friction),
    Torque(Torque),
    Output(Output),
    Variant(VariantDecl),
    Set(GearSet),
    Switch(Switch),
    Governor(Governor),
    /// Replaced by bodies and shafts right after parsing (`chain::unroll`).
    Chain(Chain),
}
