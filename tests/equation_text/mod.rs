//! The printed equations evaluate as the code does: for every variant of every built-in
//! model, the text of `Model::equations()` (what `gearbox equations` prints) is parsed back
//! by a parser written for this test ([`formula`]) and evaluated at random parameters near
//! the defaults, random states and inputs; every `q_i' = …` must equal `Model::rhs` and
//! every linear output `y = …` `Model::output`, to 1e-9 of the magnitude of the terms.
//!
//! The `where` definitions (`rho_… = …`, `M_… = …`, `F_… = …`, labelled values such as
//! `rc_stage = …`, a governor's `e_…`, `c_…`, `tau_…`, a loop's `deflection(…) = …`) are the
//! `let`s the formulas read by name.
//!
//! **Switching elements.** The printed equations of a variant with clutches, freewheels, a
//! lossy mesh or a backlash are its dynamics without the switching torques (they are
//! transmitted by mode, not by a formula): a backlash's force appears as
//! `contact(spring, damper, gap)`, the others not at all. Those variants are compared in
//! the mode in which that text is the whole law: every element [`Phase::Free`] (a clutch or
//! freewheel transmitting nothing, a backlash inside its gap, where `contact(…)` is 0) with
//! `Model::rhs_in`; a lossy mesh, which has no free phase, rolling with both efficiencies
//! set to 1 (the text is then exact: no loss). What the switching torques are in the other
//! modes is not in the text, and not checked here (`tests/switching.rs` checks them).

mod formula;

use std::collections::HashMap;

use formula::{Env, Node, parse};
use gearbox::{Model, ParamSet, Phase, SwitchKind, SwitchMode, TrainInfo, VariantVisitor};

use crate::common::{Rng, random_params};

/// The parsed text of one variant.
struct Text {
    definitions: HashMap<String, Node>,
    derivatives: Vec<Node>,
    /// `(output index, formula)` for the outputs that are formulas of the states.
    outputs: Vec<(usize, Node)>,
}

/// `NAME = FORMULA` or `NAME = FORMULA   (comment)`.
fn definition(line: &str) -> Result<(String, Node), String> {
    let (name, rest) = line
        .split_once(" = ")
        .ok_or_else(|| format!("no ` = ` in `{line}`"))?;
    let formula = rest.split_once("   (").map_or(rest, |(f, _)| f);
    let node = parse(formula).map_err(|e| format!("`{line}`: {e}"))?;
    Ok((name.trim().to_string(), node))
}

fn parse_text<M: Model<N>, const N: usize>(m: &M, free_contact: bool) -> Result<Text, String> {
    let e = m.equations();
    let mut definitions = HashMap::new();
    for d in e.definitions {
        let (n, f) = definition(d)?;
        definitions.insert(n, f);
    }
    let mut derivatives = Vec::new();
    for (i, d) in e.derivatives.iter().enumerate() {
        let (lhs, f) = definition(d)?;
        if lhs != format!("q{}'", i + 1) {
            return Err(format!("line {i} of the equations is `{d}`"));
        }
        derivatives.push(if free_contact { contact_free(f) } else { f });
    }
    let mut outputs = Vec::new();
    for (k, o) in e.outputs.iter().enumerate() {
        if o.contains("torque(") {
            continue;
        }
        let (lhs, f) = definition(o)?;
        if lhs != M::OUTPUTS[k] {
            return Err(format!("output {k} is `{o}`, not {}", M::OUTPUTS[k]));
        }
        outputs.push((k, f));
    }
    Ok(Text {
        definitions,
        derivatives,
        outputs,
    })
}

/// A backlash's `contact(…)` as 0: its force inside the gap (the free phase).
fn contact_free(n: Node) -> Node {
    let b = |x: Box<Node>| Box::new(contact_free(*x));
    match n {
        Node::Call(f, _) if f == "contact" => Node::Num(0.0),
        Node::Call(f, a) => Node::Call(f, a.into_iter().map(contact_free).collect()),
        Node::Neg(a) => Node::Neg(b(a)),
        Node::Bin(o, x, y) => Node::Bin(o, b(x), b(y)),
        Node::Pow(a, k) => Node::Pow(b(a), k),
        Node::Method(r, f, a) => Node::Method(b(r), f, a.into_iter().map(contact_free).collect()),
        Node::Deriv(x, a) => Node::Deriv(x, b(a)),
        n => n,
    }
}

/// The mode the text is compared in (see the module documentation), and the parameters
/// that mode needs (a lossy mesh's efficiencies, by their names `eta…`, at 1).
fn comparison_mode<M: Model<N>, const N: usize>() -> (SwitchMode, bool) {
    let mut mode = SwitchMode::new(M::SWITCHES.len());
    let mut lossless = false;
    for (i, s) in M::SWITCHES.iter().enumerate() {
        if s.kind == SwitchKind::Lossy {
            lossless = true;
        } else {
            mode.set_phase(i, Phase::Free);
        }
    }
    (mode, lossless)
}

/// A random state: speeds in ±100 rad/s, angles in ±0.01 rad (a mesh phase in ±π), line
/// deflections in ±10 µm, governor integrals in ±50 N·m.
fn random_state<M: Model<N>, const N: usize>(rng: &mut Rng) -> [f64; N] {
    core::array::from_fn(|i| {
        let scale = match M::STATE_UNITS[i] {
            "rad/s" => 100.0,
            "rad" if M::STATES[i].starts_with("phase(") => std::f64::consts::PI,
            "rad" => 0.01,
            "m" => 1e-5,
            _ => 50.0,
        };
        scale * rng.uniform(-1.0, 1.0)
    })
}

struct RoundTrip {
    seed: u64,
}

impl VariantVisitor for RoundTrip {
    type Output = Result<usize, String>;
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        let (mode, lossless) = comparison_mode::<M, N>();
        let has_backlash = M::SWITCHES.iter().any(|s| s.kind == SwitchKind::Backlash);
        let text = parse_text(&m, has_backlash)?;
        let info = <M::Params as ParamSet>::INFO;
        let defaults = M::Params::default().values();
        let mut rng = Rng::new(self.seed);
        let samples = if N > 100 { 4 } else { 40 };
        for _ in 0..samples {
            let mut p = random_params(&defaults, &mut rng, 1.2);
            for (k, i) in info.iter().enumerate() {
                if lossless && i.name.starts_with("eta") {
                    p[k] = 1.0;
                }
            }
            let x = random_state::<M, N>(&mut rng);
            let u: Vec<f64> = M::INPUTS.iter().map(|_| rng.uniform(-50.0, 50.0)).collect();
            let mut values: HashMap<String, f64> = HashMap::new();
            values.extend(info.iter().zip(&p).map(|(i, v)| (i.name.to_string(), *v)));
            values.extend(M::INPUTS.iter().zip(&u).map(|(n, v)| (n.to_string(), *v)));
            values.extend((0..N).map(|i| (format!("q{}", i + 1), x[i])));
            let env = Env::new(values, text.definitions.clone());
            let f = m.rhs_in(&p, &x, &u, &mode);
            let what = |s: &str| {
                format!(
                    "{}/{} {s} at p = {p:?}, x = {x:?}, u = {u:?}",
                    M::TRAIN,
                    M::VARIANT
                )
            };
            for (i, d) in text.derivatives.iter().enumerate() {
                let t = env
                    .eval(d)
                    .map_err(|e| what(&format!("q{}': {e}", i + 1)))?;
                compare(t, f[i], || {
                    what(&format!("q{}' = {}", i + 1, m.equations().derivatives[i]))
                })?;
            }
            for (k, o) in &text.outputs {
                let t = env.eval(o).map_err(|e| what(&format!("output {k}: {e}")))?;
                compare(t, m.output(*k, &p, &x), || what(M::OUTPUTS[*k]))?;
            }
        }
        Ok(N)
    }
}

/// The text's value against the code's, to 1e-9 of the magnitude of its terms.
fn compare(t: formula::V, code: f64, what: impl Fn() -> String) -> Result<(), String> {
    let scale = t.m.max(code.abs()).max(1e-300);
    if (t.v - code).abs() <= 1e-9 * scale {
        Ok(())
    } else {
        Err(format!(
            "{}: text {} vs code {code} (|diff| {:e}, scale {scale:e})",
            what(),
            t.v,
            (t.v - code).abs()
        ))
    }
}

#[test]
fn printed_equations_evaluate_as_the_code_for_every_variant() {
    let mut variants = 0;
    let mut failures = Vec::new();
    for (t, info) in gearbox::models::TRAINS.iter().enumerate() {
        for (k, v) in info.variants.iter().enumerate() {
            let info: &'static TrainInfo = info;
            let rt = RoundTrip {
                seed: 1000 + 100 * t as u64 + k as u64,
            };
            let r = std::thread::Builder::new()
                .stack_size(64 << 20)
                .spawn(move || gearbox::models::visit(info.name, Some(v.name), rt))
                .unwrap()
                .join()
                .unwrap()
                .map_err(|e| e.to_string())
                .and_then(|r| r);
            match r {
                Ok(_) => variants += 1,
                Err(e) => failures.push(e),
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    assert!(variants >= 20, "{variants} variants");
}

gearbox::gear_train! {
    /// The pair: a mesh damping `c - beta/(r1*r1/j1 + r2*r2/j2)` (a damping reduced
    /// by the inverse of the mesh's effective mass), which a product must keep whole, and a
    /// mesh phase following the pinion (its error's rate a derivative by the phase).
    pub train reduced_damping {
        param j1 = 1.0e-3;
        param j2 = 4.0e-3;
        param r1 = 0.04;
        param r2 = 0.08;
        param z1 = 20.0;
        param z2 = 40.0;
        param k = 2.0e8;
        param c = 500.0;
        param beta = 0.5;
        param e1 = 1.0e-6;
        input t1;
        body pinion { inertia: j1 }
        body gear { inertia: j2 }
        mesh mesh: pinion(r1) -> gear(r2) {
            teeth: z1 -> z2,
            compliant {
                stiffness: k,
                damping: c - beta / (r1 * r1 / j1 + r2 * r2 / j2),
                error: |phi| e1 * phi.sin(),
            },
        }
        torque t1 -> pinion;
        output dte = deflection(mesh);
    }
}

/// The case: the compound damping is printed in parentheses where it multiplies
/// the deflection rate, and the whole text evaluates as the code.
#[test]
fn a_compound_damping_keeps_its_parentheses() {
    use reduced_damping::Compliant as R;
    let e = R.equations();
    let q1 = e.derivatives[0];
    assert!(
        q1.contains("(c - beta/(r1*r1/j1 + r2*r2/j2))*(r1*q1 - r2*q2"),
        "{q1}"
    );
    let n = RoundTrip { seed: 7 }.visit(R).unwrap();
    assert_eq!(n, 4);
    // The text, without the parentheses, is a different value: the comparison
    // tells them apart.
    let wrong = q1.replace(
        "(c - beta/(r1*r1/j1 + r2*r2/j2))*",
        "c - beta/(r1*r1/j1 + r2*r2/j2)*",
    );
    let p = reduced_damping::Params::default().values();
    let info = <reduced_damping::Params as ParamSet>::INFO;
    let x = [3.0, -1.0, 2e-6, 0.4];
    let mut values: HashMap<String, f64> = info
        .iter()
        .zip(&p)
        .map(|(i, v)| (i.name.to_string(), *v))
        .collect();
    values.insert("t1".into(), 5.0);
    values.extend((0..4).map(|i| (format!("q{}", i + 1), x[i])));
    let env = Env::new(values, HashMap::new());
    let f = R.rhs(&p, &x, &[5.0]);
    let eval = |t: &str| env.eval(&definition(t).unwrap().1).unwrap();
    assert!(compare(eval(q1), f[0], String::new).is_ok());
    assert!(compare(eval(&wrong), f[0], String::new).is_err());
}

/// A divisor that is a sum is parenthesised: shaft10's end lumps weigh
/// `j_motor + j_shaft/(2*(10 + 1))`.
#[test]
fn a_compound_mass_divides_whole() {
    struct First;
    impl VariantVisitor for First {
        type Output = String;
        fn visit<M: Model<N>, const N: usize>(self, m: M) -> String {
            m.equations().derivatives[0].to_string()
        }
    }
    let q1 = gearbox::models::visit("shaft10", None, First).unwrap();
    assert!(q1.ends_with(")/(j_motor + j_shaft/(2*(10 + 1)))"), "{q1}");
}
