//! State names, units and the readable equations (what `gearbox equations` prints).

use super::code::{mass_name, mass_sym, members_text};
use crate::derive::{SpringRole, State, Variant};
use crate::model::Train;
use crate::sym::Sym;

pub fn state_name(train: &Train, v: &Variant, s: State) -> String {
    match s {
        State::Speed { block, coord } => {
            format!("speed({})", train.body_name(v.blocks[block].coords[coord]))
        }
        State::Deflection(e) => format!("deflection({})", v.elements[e].name),
        State::Phase(e) => format!("phase({})", v.elements[e].name),
        State::Integral(_) | State::Filter(_) => super::governor::state_name(train, s),
    }
}

pub fn state_meaning(train: &Train, v: &Variant, s: State) -> String {
    match s {
        State::Integral(_) | State::Filter(_) => super::governor::state_meaning(train, s),
        State::Speed { block, coord } => {
            let bl = &v.blocks[block];
            let rep = train.body_name(bl.coords[coord]);
            if bl.members.len() == 1 {
                format!("speed({rep}) [rad/s]")
            } else if bl.dof() == 1 {
                let others: Vec<String> = bl
                    .members
                    .iter()
                    .filter(|&&b| b != bl.coords[0])
                    .map(|&b| train.body_name(b))
                    .collect();
                format!(
                    "speed({rep}) [rad/s], representing the rigid cluster with {}",
                    others.join(", ")
                )
            } else {
                format!(
                    "speed({rep}) [rad/s], a coordinate of the block {{{}}} ({} degrees of freedom)",
                    members_text(train, bl),
                    bl.dof()
                )
            }
        }
        State::Deflection(e) => {
            let el = &v.elements[e];
            let w: Vec<(bool, Sym)> =
                el.w.iter()
                    .map(|(b, k)| {
                        (
                            false,
                            Sym::mul2(
                                k.clone(),
                                Sym::name("", format!("angle({})", train.body_name(*b))),
                            ),
                        )
                    })
                    .collect();
            format!(
                "deflection({}) = {} [{}]",
                el.name,
                Sym::add(w).text(),
                el.kind.deflection_unit()
            )
        }
        State::Phase(e) => {
            let el = &v.elements[e];
            let Some(x) = &el.excitation else {
                return format!("phase({}) [rad]", el.name);
            };
            let z = train.value_sym(x.teeth).text();
            match x.imposed {
                None => {
                    let h = x
                        .housing
                        .map(|h| format!(" - angle({})", train.body_name(h)))
                        .unwrap_or_default();
                    format!(
                        "phase({}) = {z}·(angle({}){h}), the mesh phase of the teeth of {} [rad]",
                        el.name,
                        train.body_name(x.gear),
                        train.body_name(x.gear)
                    )
                }
                Some(w) => format!(
                    "phase({}) = {z}·{}·t, the mesh phase at the imposed mean speed [rad]",
                    el.name,
                    train.value_sym(w).text()
                ),
            }
        }
    }
}

pub fn state_unit(v: &Variant, s: State) -> &'static str {
    match s {
        State::Speed { .. } => "rad/s",
        State::Deflection(e) => v.elements[e].kind.deflection_unit(),
        State::Phase(_) => "rad",
        State::Integral(_) => "N·m",
        State::Filter(_) => "rad/s",
    }
}

/// The definitions the equations use: ratios, block masses, derived values, deflections
/// that close loops.
pub fn definitions(train: &Train, v: &Variant) -> Vec<String> {
    let mut defs: Vec<String> = Vec::new();
    for val in &train.values {
        if let Some(l) = &val.label {
            defs.push(format!("{l} = {}", val.text));
        }
    }
    for bl in &v.blocks {
        for &b in &bl.members {
            let name = train.body_name(b);
            let combo: Vec<Sym> = (0..bl.dof())
                .filter(|&k| !bl.t[&b][k].is_zero())
                .map(|k| {
                    Sym::mul2(
                        v.rho(train, b, k),
                        Sym::name("", format!("speed({})", train.body_name(bl.coords[k]))),
                    )
                })
                .collect();
            for k in 0..bl.dof() {
                let c = &bl.t[&b][k];
                let Sym::Name(n) = v.rho(train, b, k) else {
                    continue;
                };
                if bl.dof() == 1 {
                    defs.push(format!(
                        "{} = {}   (speed({name}) = {} * speed({}))",
                        n.text,
                        c.sym.text(),
                        n.text,
                        train.body_name(bl.coords[0])
                    ));
                } else {
                    defs.push(format!(
                        "{} = {}   (speed({name}) = {})",
                        n.text,
                        c.sym.text(),
                        Sym::sum(combo.clone()).text()
                    ));
                }
            }
        }
    }
    for (c, bl) in v.blocks.iter().enumerate() {
        if bl.dof() == 1 {
            if let Sym::Name(n) = mass_name(train, v, c, 0, 0)
                && n.inline.is_none()
            {
                defs.push(format!(
                    "{} = {}   (reflected inertia of the cluster)",
                    n.text,
                    mass_sym(train, v, c, 0, 0).text()
                ));
            }
            continue;
        }
        for i in 0..bl.dof() {
            for j in i..bl.dof() {
                if let Sym::Name(n) = mass_name(train, v, c, i, j) {
                    defs.push(format!(
                        "{} = {}   (mass matrix of the block {{{}}})",
                        n.text,
                        mass_sym(train, v, c, i, j).text(),
                        members_text(train, bl)
                    ));
                }
            }
        }
    }
    for (i, r) in v.roles.iter().enumerate() {
        if let Some(SpringRole::Dependent(_)) = r
            && let Some(d) = super::code::deflection_sym(v, i)
        {
            defs.push(format!(
                "deflection({}) = {}   (its spring closes a loop)",
                v.elements[i].name,
                d.text()
            ));
        }
    }
    defs.extend(super::governor::definitions(train, v));
    defs
}
