//! The resolved train: every name looked up once, every value an index into
//! [`Train::values`], every treatment an enum with what it contributes to a variant. Built by
//! `resolve/`, read by `derive/` (per variant) and `expand/`.

use proc_macro2::{Span, TokenStream};
use syn::{Expr, Ident};

use crate::sym::Sym;

/// What validation requires of a value: any sign, `≥ 0` or `> 0` (mirrors gearbox-core's
/// `ParamKind`, which the generated `ParamInfo` carries). Ordered by strictness, so a
/// parameter used by several values needs the strictest.
#[derive(Clone, Copy, PartialEq, Eq, Debug, PartialOrd, Ord)]
pub enum ParamKind {
    Free = 0,
    NonNegative = 1,
    Positive = 2,
}

pub struct Param {
    pub name: Ident,
    pub default: f64,
    pub doc: String,
    pub unit: String,
    pub need: ParamKind,
    pub role: String,
}

pub struct Input {
    pub name: Ident,
}

/// An element value (inertia, radius, stiffness, damping): a parameter or an expression.
pub struct Value {
    /// The generic code (a parameter's name, or the rewritten expression).
    pub code: TokenStream,
    pub text: String,
    /// The single parameter it is, if so.
    pub param: Option<usize>,
    pub need: ParamKind,
    pub role: String,
    /// Values at the check samples (None where not evaluable).
    pub samples: Option<Vec<f64>>,
    pub span: Span,
    /// A name the equations use for a derived value (`rp_stage` for a planet radius), with a
    /// definition line `rp_stage = (r_r - r_s)/2`.
    pub label: Option<String>,
}

/// A body: a declared inertia, or one the macro generates (the planets of a planetary set).
pub struct Body {
    pub name: Ident,
    pub inertia: usize,
    pub generated: bool,
}

/// A kinetic-energy term beyond the bodies' own spin, `½·J·(Σ cᵢ Ωᵢ)²`: the orbital mass of
/// planets on their carrier, the spider gears of a differential.
#[derive(Clone)]
pub struct InertiaTerm {
    pub inertia: Sym,
    pub speed: Vec<(usize, Sym)>,
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum ElemKind {
    Shaft,
    Damper,
    Friction,
    CompliantMesh,
    SlipMesh,
}

impl ElemKind {
    /// Unit of the deflection `w·θ`: meshes act along the line of action (m), the rest in rad.
    pub fn deflection_unit(self) -> &'static str {
        match self {
            ElemKind::CompliantMesh | ElemKind::SlipMesh => "m",
            _ => "rad",
        }
    }
}

#[derive(Clone)]
pub struct Law {
    pub var: Ident,
    pub body: Expr,
}

/// A force element: a direction over body angles (the rate of its deflection is the direction
/// times the body speeds) and a law of that deflection and its rate.
#[derive(Clone)]
pub struct Element {
    pub name: String,
    pub kind: ElemKind,
    /// Nonzero entries of the direction `w` over bodies (ground omitted).
    pub w: Vec<(usize, Sym)>,
    /// A linear spring's stiffness.
    pub stiffness: Option<usize>,
    /// A nonlinear spring: its force as a law of the deflection, and optionally its stored
    /// energy (else the law's integral by Gauss–Legendre quadrature).
    pub spring_law: Option<UserLaw>,
    pub energy_law: Option<UserLaw>,
    pub damping: Option<usize>,
    /// A friction law of the sliding speed.
    pub law: Option<Law>,
    /// Backlash: the spring and damper act only outside a gap.
    pub play: Option<Play>,
    /// A compliant mesh whose stiffness varies with its mesh phase, or with a transmission
    /// error: adds the phase as a state.
    pub excitation: Option<MeshExcitation>,
    /// The declaring token, for errors.
    pub span: Span,
}

/// The excitation of a compliant mesh: its stiffness `k·v(φ)` and its transmission error
/// `e(φ)` (added to the deflection) as laws of the mesh phase `φ`, a state with
/// `φ̇ = z·(Ω_gear − Ω_housing)` (the phase of the teeth of the first gear, `phase: angle`,
/// the default) or `φ̇ = z·Ω̄` (`phase: speed(EXPR)`, an imposed mean speed).
#[derive(Clone)]
pub struct MeshExcitation {
    pub teeth: usize,
    pub gear: usize,
    pub housing: Option<usize>,
    pub variation: Option<UserLaw>,
    pub error: Option<UserLaw>,
    /// The imposed mean speed (a value of parameters and inputs); `None`: the gear's angle.
    pub imposed: Option<usize>,
}

/// The play of a contact: total gap `b` (free range `±b/2`) and how damping acts at
/// contact.
#[derive(Clone, Copy)]
pub struct Play {
    pub backlash: usize,
    /// `limited`: the damping torque is limited by the spring torque (Modelica's
    /// ElastoBacklash, continuous at contact); else the contact force is clipped at zero
    /// (ElastoBacklash2: it never pulls).
    pub limited: bool,
}

impl Element {
    pub fn is_spring(&self) -> bool {
        self.stiffness.is_some() || self.spring_law.is_some()
    }
}

/// What an element with treatments (a mesh, a planetary set, a differential) puts into a
/// variant that uses one of its treatments.
#[derive(Clone, Default)]
pub struct Contribution {
    /// Linear constraints on body speeds, `Σ gᵢ Ωᵢ = 0` (ground omitted).
    pub rows: Vec<Vec<(usize, Sym)>>,
    /// Force elements (contact springs and dampers).
    pub elements: Vec<Element>,
    pub inertia_terms: Vec<InertiaTerm>,
    /// A lossy mesh: its constraint row is `rows[0]`.
    pub lossy: Option<LossySpec>,
}

/// A lossy mesh: its gears and its efficiencies when gear `a` drives (forward) and when
/// gear `b` drives (backward).
#[derive(Clone, Copy)]
pub struct LossySpec {
    pub a: usize,
    pub b: usize,
    pub forward: usize,
    pub backward: usize,
}

/// One treatment of an element.
pub struct Treatment {
    /// Its name, which is the variant's.
    pub name: String,
    /// Written by the user (a mesh without a list is implicitly `rigid`, which names no
    /// variant).
    pub explicit: bool,
    pub contribution: Contribution,
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum TreatedKind {
    Mesh,
    Planetary,
    Differential,
}

impl TreatedKind {
    pub fn what(self) -> &'static str {
        match self {
            TreatedKind::Mesh => "mesh",
            TreatedKind::Planetary => "planetary set",
            TreatedKind::Differential => "differential",
        }
    }
}

/// A mesh, planetary set or differential: its treatments, the first being its default.
pub struct Treated {
    pub name: Ident,
    pub kind: TreatedKind,
    pub span: Span,
    pub treatments: Vec<Treatment>,
}

impl Treated {
    /// The treatment this element uses in variant `v`: its own of that name, else its first.
    pub fn in_variant(&self, v: &str) -> &Treatment {
        self.treatments
            .iter()
            .find(|t| t.name == v)
            .unwrap_or(&self.treatments[0])
    }
}

/// A contact with tooth counts (a mesh, or the sun–planet and ring–planet meshes of a
/// planetary set): its mesh frequency is `teeth · |Ω_gear − Ω_housing|` (rad/s), the rate at
/// which teeth of `gear` pass the contact.
pub struct Toothed {
    pub name: String,
    pub kind: TreatedKind,
    /// The gear whose teeth are counted (`None`: ground) and its tooth count (a value).
    pub gear: Option<usize>,
    pub teeth: usize,
    /// The other gear (the ring of a planetary set) and its tooth count.
    pub other: Option<usize>,
    pub other_teeth: usize,
    /// The body carrying the gear axes (a planet carrier, a housing); `None`: the frame.
    pub housing: Option<usize>,
}

pub struct Torque {
    pub input: usize,
    pub body: usize,
}

/// A law the user writes for a capacity or a spring: an expression of the parameters and
/// inputs, or a closure of one variable (`|w| …`, `|d| …`).
#[derive(Clone)]
pub struct UserLaw {
    pub var: Option<Ident>,
    pub body: Expr,
}

/// What kind of switching element (mirrors gearbox-core's `SwitchKind`).
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum SwitchKind {
    /// A clutch, or a brake (a clutch to ground).
    Clutch,
    Freewheel,
}

/// A clutch, brake or freewheel: a direction (slip `w·Ω`) and capacities.
pub struct SwitchElem {
    pub name: String,
    pub kind: SwitchKind,
    pub w: Vec<(usize, Sym)>,
    /// Sliding torque as a law of the slip speed's magnitude (≥ 0); none: zero.
    pub kinetic: Option<UserLaw>,
    /// Breakaway torque; none: the kinetic one at zero slip.
    pub holding: Option<UserLaw>,
}

/// A speed governor: a PI controller (with an optional filtered derivative, output limits
/// and back-calculation anti-windup) that sets a torque on `body` from the speed of `sensor`
/// and a reference; the applied torque is scaled by an availability (see `grammar.md`,
/// *Governors*).
pub struct Governor {
    pub name: String,
    /// The body the torque acts on.
    pub body: usize,
    /// The body whose speed is measured.
    pub sensor: usize,
    /// The reference speed (rad/s): an expression of the parameters and inputs.
    pub reference: UserLaw,
    /// Gains (values): proportional (N·m·s/rad), integral (N·m/rad), derivative (N·m·s²/rad).
    pub kp: usize,
    pub ki: usize,
    /// The derivative: its gain and its filter time constant (s); adds the filter's state.
    pub derivative: Option<(usize, usize)>,
    /// Output limits (N·m).
    pub min: Option<usize>,
    pub max: Option<usize>,
    /// Droop (rad/s per N·m of integral torque): the steady speed falls by `droop·τ`.
    pub droop: Option<usize>,
    /// The anti-windup tracking time constant (s); `None`: `kp/ki`.
    pub tracking: Option<usize>,
    /// The availability (1 = the full torque): an expression of the parameters and inputs.
    pub availability: Option<UserLaw>,
}

/// A term of an output: coefficient × angle/speed/deflection.
pub enum Target {
    Angle(usize),
    Speed(usize),
    Deflection(String, Span),
    /// The force an element transmits (not a combination of the states).
    Torque(String, Span),
}

pub struct Output {
    pub name: Ident,
    pub terms: Vec<(Sym, Target)>,
    pub span: Span,
    pub unit: String,
}

pub enum StateRef {
    Speed(Ident),
    Deflection(Ident),
}

/// A `variant NAME { states [...] }` block.
pub struct VariantDecl {
    pub name: Ident,
    pub doc: String,
    pub states: Option<(Span, Vec<StateRef>)>,
}

/// The direction of a named element over the bodies, whatever its treatment in a variant
/// (an output may name a mesh that is rigid in one variant and a spring in another).
pub struct Direction {
    pub name: String,
    pub w: Vec<(usize, Sym)>,
    pub unit: &'static str,
}

pub struct Train {
    pub krate: TokenStream,
    pub vis: syn::Visibility,
    pub name: Ident,
    pub doc: String,
    pub params: Vec<Param>,
    pub inputs: Vec<Input>,
    pub values: Vec<Value>,
    pub bodies: Vec<Body>,
    /// Shafts, dampers and friction laws, in declaration order: in every variant.
    pub elements: Vec<Element>,
    /// Meshes, planetary sets and differentials, in declaration order.
    pub treated: Vec<Treated>,
    pub torques: Vec<Torque>,
    /// Clutches, brakes and freewheels, in declaration order: in every variant.
    pub switches: Vec<SwitchElem>,
    /// Speed governors, in declaration order: in every variant.
    pub governors: Vec<Governor>,
    pub outputs: Vec<Output>,
    pub decls: Vec<VariantDecl>,
    pub directions: Vec<Direction>,
    /// Meshes and planetary sets with tooth counts, in declaration order.
    pub toothed: Vec<Toothed>,
}

/// Number of parameter samples used for numeric checks (defaults + perturbed sets).
pub const SAMPLES: usize = 4;

impl Train {
    /// The variants' names: every treatment written out, in order of first appearance;
    /// without any, the implicit ones (`rigid` for a mesh without a list); `default` for a
    /// train without meshes or gear sets.
    pub fn variant_names(&self) -> Vec<String> {
        let any_explicit = self
            .treated
            .iter()
            .any(|t| t.treatments.iter().any(|tr| tr.explicit));
        let mut names: Vec<String> = Vec::new();
        for t in &self.treated {
            for tr in t
                .treatments
                .iter()
                .filter(|tr| tr.explicit || !any_explicit)
            {
                if !names.contains(&tr.name) {
                    names.push(tr.name.clone());
                }
            }
        }
        if names.is_empty() {
            names.push("default".into());
        }
        names
    }

    /// The symbol of a value: its parameter, its label, or the `let` bound to the expression.
    pub fn value_sym(&self, v: usize) -> Sym {
        let val = &self.values[v];
        match (val.param, &val.label) {
            (Some(p), _) => {
                let id = &self.params[p].name;
                let n = id.to_string();
                Sym::valued(n.clone(), n, v).with_span(id.span())
            }
            (None, Some(l)) => Sym::valued(format!("__v{v}"), l.clone(), v),
            (None, None) => Sym::valued(format!("__v{v}"), val.text.clone(), v),
        }
    }

    /// The evaluation environment of sample `s`: every value's number (NaN if unknown).
    pub fn sample_env(&self, s: usize) -> Vec<f64> {
        self.values
            .iter()
            .map(|v| v.samples.as_ref().map_or(f64::NAN, |x| x[s]))
            .collect()
    }

    /// Every sample environment.
    pub fn sample_envs(&self) -> Vec<Vec<f64>> {
        (0..SAMPLES).map(|s| self.sample_env(s)).collect()
    }

    pub fn body_name(&self, b: usize) -> String {
        self.bodies[b].name.to_string()
    }
}
