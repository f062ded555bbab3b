//! Hand-written models shared by the analysis tests.

use num_dual::DualNum;

use crate::model::params::{ParamError, ParamInfo, ParamKind, ParamSet, check_param};
use crate::model::{Equations, Model, Power, Spring, Structure};

/// The report's Table 1 parameters (c3 = 1.5 is its linear drag coefficient).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TiltParams {
    pub j1: f64,
    pub j2: f64,
    pub j3: f64,
    pub k1: f64,
    pub b1: f64,
    pub r2: f64,
    pub r3: f64,
    pub c3: f64,
    pub beta: f64,
}

impl Default for TiltParams {
    fn default() -> Self {
        Self {
            j1: 2.0,
            j2: 1.0,
            j3: 0.5,
            k1: 1000.0,
            b1: 10.0,
            r2: 0.5,
            r3: 0.25,
            c3: 1.5,
            beta: 5.0,
        }
    }
}

const fn info(name: &'static str, default: f64, kind: ParamKind) -> ParamInfo {
    ParamInfo {
        name,
        default,
        unit: "",
        doc: "",
        kind,
        role: name,
    }
}

impl ParamSet for TiltParams {
    const INFO: &'static [ParamInfo] = &[
        info("j1", 2.0, ParamKind::Positive),
        info("j2", 1.0, ParamKind::Positive),
        info("j3", 0.5, ParamKind::Positive),
        info("k1", 1000.0, ParamKind::Positive),
        info("b1", 10.0, ParamKind::NonNegative),
        info("r2", 0.5, ParamKind::Positive),
        info("r3", 0.25, ParamKind::Positive),
        info("c3", 1.5, ParamKind::NonNegative),
        info("beta", 5.0, ParamKind::NonNegative),
    ];

    fn values(&self) -> Vec<f64> {
        vec![
            self.j1, self.j2, self.j3, self.k1, self.b1, self.r2, self.r3, self.c3, self.beta,
        ]
    }

    fn from_values(v: &[f64]) -> Result<Self, ParamError> {
        if v.len() != 9 {
            return Err(ParamError::Length {
                expected: 9,
                got: v.len(),
            });
        }
        Ok(Self {
            j1: v[0],
            j2: v[1],
            j3: v[2],
            k1: v[3],
            b1: v[4],
            r2: v[5],
            r3: v[6],
            c3: v[7],
            beta: v[8],
        })
    }

    fn validate(&self) -> Result<(), ParamError> {
        for (i, v) in self.values().into_iter().enumerate() {
            check_param(&Self::INFO[i], v)?;
        }
        Ok(())
    }
}

/// The report's rigid tiltrotor, equations (20)–(22), written by hand:
/// q1 = Ω1, q2 = θ1 − θ2, q3 = Ω3,
/// q̇1 = (Tm − K1 q2 − B1 q1)/J1,
/// q̇2 = q1 − (R3/R2) q3,
/// q̇3 = K1 R2 R3/(J2 R3² + J3 R2²) q2 − R2²/(J2 R3² + J3 R2²) (c3 q3 + β q3³).
/// Outputs: `twist` = q2, and `twist_rate` = q1 − (R3/R2) q3 (the report's C).
#[derive(Clone, Copy, Debug, Default)]
pub struct Rigid;

impl Model<3> for Rigid {
    type Params = TiltParams;
    const TRAIN: &'static str = "tiltrotor";
    const VARIANT: &'static str = "rigid (hand-written)";
    const STATES: [&'static str; 3] = ["speed(input)", "deflection(shaft)", "speed(gear3)"];
    const STATE_UNITS: [&'static str; 3] = ["rad/s", "rad", "rad/s"];
    const INPUTS: &'static [&'static str] = &["tm"];
    const OUTPUTS: &'static [&'static str] = &["twist", "twist_rate"];
    const OUTPUT_UNITS: &'static [&'static str] = &["rad", "rad/s"];

    fn rhs<D: DualNum<Primitive = f64> + Copy>(&self, p: &[D], x: &[D; 3], u: &[D]) -> [D; 3] {
        let [j1, j2, j3, k1, b1, r2, r3, c3, beta] =
            [p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8]];
        let [q1, q2, q3] = *x;
        let tm = u[0];
        let den = j2 * r3 * r3 + j3 * r2 * r2;
        let t_nld = c3 * q3 + beta * q3 * q3 * q3;
        [
            (tm - k1 * q2 - b1 * q1) / j1,
            q1 - r3 / r2 * q3,
            k1 * r2 * r3 / den * q2 - r2 * r2 / den * t_nld,
        ]
    }

    fn output<D: DualNum<Primitive = f64> + Copy>(&self, index: usize, p: &[D], x: &[D; 3]) -> D {
        match index {
            0 => x[1],
            _ => x[0] - p[6] / p[5] * x[2],
        }
    }

    fn energy<D: DualNum<Primitive = f64> + Copy>(&self, p: &[D], x: &[D; 3]) -> D {
        let [j1, j2, j3, k1] = [p[0], p[1], p[2], p[3]];
        let r = p[6] / p[5];
        let half = D::from(0.5);
        half * j1 * x[0] * x[0] + half * (j2 * r * r + j3) * x[2] * x[2] + half * k1 * x[1] * x[1]
    }

    fn power<D: DualNum<Primitive = f64> + Copy>(&self, p: &[D], x: &[D; 3], u: &[D]) -> Power<D> {
        let [b1, c3, beta] = [p[4], p[7], p[8]];
        let t_nld = c3 * x[2] + beta * x[2] * x[2] * x[2];
        Power {
            input: u[0] * x[0],
            dissipated: b1 * x[0] * x[0] + t_nld * x[2],
        }
    }

    fn equations(&self) -> Equations {
        Equations {
            states: &[
                ("q1", "speed(input)"),
                ("q2", "deflection(shaft) = angle(input) - angle(gear2)"),
                ("q3", "speed(gear3)"),
            ],
            definitions: &["M = j2*(r3/r2)^2 + j3"],
            derivatives: &[
                "q1' = (tm - k1*q2 - b1*q1)/j1",
                "q2' = q1 - r3/r2*q3",
                "q3' = (k1*(r3/r2)*q2 - (c3*q3 + beta*q3^3))/M",
            ],
            outputs: &["twist = q2", "twist_rate = q1 - r3/r2*q3"],
        }
    }

    fn structure(&self, p: &[f64]) -> Structure {
        let r = p[6] / p[5];
        Structure::new(
            vec![0, 2],
            vec![p[0], p[1] * r * r + p[2]],
            &[],
            vec![Spring {
                state: Some(1),
                stiffness: p[3],
                w: vec![1.0, -r],
            }],
        )
    }
}
