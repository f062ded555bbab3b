//! The drive system of a V-22-class tiltrotor: two engines with speed governors, freewheels,
//! proprotor gearboxes (two reduction stages and a final planetary), the rotors, the
//! tilt-axis gearboxes and the cross-wing interconnect shaft with its mid-wing gearbox.
//!
//! Public figures, where they exist, are cited in each parameter's doc; the rest is
//! estimated, and the doc says from what. Sources:
//!
//! * [Boeing] Boeing, "V-22 Osprey Tiltrotor", <http://www.boeing.com/boeing/history/boeing/v22.page>:
//!   rotor diameter 38 ft, two 6,150 shp Allison T406-AD-400 engines;
//! * [AvMag] The Aviation Magazine No 52 (2017), p. 48: wingspan 45 ft 10 in;
//! * [Proprotor] "Proprotor" (encyclopedia article, citing Norton 2004 and Whittle 2015):
//!   both engines drive a common interconnect so one engine can drive both proprotors, and
//!   the V-22 is generally not capable of hovering on one engine (at full weight).

gearbox_core::gear_train! {
    /// Per side (`_l` left, `_r` right): the engine's power turbine, governed by a PI
    /// controller on its own speed, drives the proprotor gearbox through a freewheel; the
    /// gearbox's input pinion drives a spiral-bevel stage, a spur stage and a planetary
    /// stage (ring fixed) whose carrier is the mast; the mast, a torsional spring, carries
    /// the rotor, whose aerodynamic torque is `cq·Ω²` with the coefficient `cq` an input (the
    /// collective). The tilt-axis gearbox takes the interconnect drive off the input pinion;
    /// the interconnect shaft crosses the wing in two halves (lumped chains) to the mid-wing
    /// gearbox. Rigid meshes in variant `rigid`, contact springs in `compliant`.
    pub train tiltrotor_drive {
        /// Power-turbine inertia of each engine (estimated: a two-stage power turbine of about
        /// 30 kg at a 0.14 m radius of gyration) [kg·m²]
        param j_e = 0.6;
        /// Engine drag on the power turbine when its torque is gone (estimated: windage, about
        /// 80 N·m at the governed speed) [N·m·s/rad]
        param c_e = 0.05;
        /// Speed reference of both governors (estimated: the T406's 15,000 rpm output speed,
        /// 1570.8 rad/s, as commonly quoted, plus the droop at the hover torque; `gearbox
        /// study` sets it so that the rotors trim at the governed speed) [rad/s]
        param n_ref = 1580.0;
        /// Rated power of each engine: 6,150 shp [Boeing] [W]
        param p_e = 4.586e6;
        /// Proportional gain of each governor (estimated: a closed loop of about 3 rad/s,
        /// ζ ≈ 0.7, on the inertia one engine sees, about 3.7 kg·m²) [N·m·s/rad]
        param kp = 15.0;
        /// Integral gain of each governor (estimated, as `kp`) [N·m/rad]
        param ki = 35.0;
        /// Droop of each governor (estimated: 1 % of the governed speed at the rated torque;
        /// makes the two governors share the load equally) [rad/s/N·m]
        param droop = 5.4e-3;

        /// Input pinion inertia (estimated) [kg·m²]
        param j_in = 0.02;
        /// Bevel gear and spur pinion inertia (estimated) [kg·m²]
        param j_g1 = 0.15;
        /// Spur gear and sun inertia (estimated) [kg·m²]
        param j_g2 = 0.4;
        /// Carrier and mast inertia, without the planets (estimated) [kg·m²]
        param j_c = 3.0;
        /// Inertia of each planet about its axis (estimated) [kg·m²]
        param j_p = 0.05;
        /// Mass of each planet (estimated) [kg]
        param m_p = 8.0;
        /// Input pinion pitch radius (estimated; the overall ratio 36.46 gives the rotor speed
        /// from the engine speed) [m]
        param r_in = 0.05;
        /// Bevel gear pitch radius (estimated: stage ratio 2.5) [m]
        param r_g1 = 0.125;
        /// Spur pinion pitch radius (estimated) [m]
        param r_p2 = 0.06;
        /// Spur gear pitch radius (estimated: stage ratio 2.5) [m]
        param r_g2 = 0.15;
        /// Sun pitch radius (estimated) [m]
        param r_s = 0.06;
        /// Ring pitch radius (estimated: planetary ratio 1 + 116/24) [m]
        param r_r = 0.29;
        /// Tilt-axis take-off gear pitch radius (estimated: the interconnect at half the
        /// engine speed) [m]
        param r_t = 0.1;
        /// Mid-wing gearbox gear pitch radius (estimated: ratio 1) [m]
        param r_m = 0.08;
        /// Tilt-axis take-off gear inertia (estimated) [kg·m²]
        param j_t = 0.05;
        /// Mid-wing gearbox gear inertia (estimated) [kg·m²]
        param j_m = 0.05;

        /// Rotor inertia (estimated: three blades of about 130 kg over the 5.8 m radius of
        /// the 38 ft rotor [Boeing], m·R²/3 each) [kg·m²]
        param j_rot = 4400.0;
        /// Mast torsional stiffness (estimated: a steel tube 0.2/0.16 m over 1.5 m) [N·m/rad]
        param k_mast = 4.95e6;
        /// Mast damping (estimated: 2 % of critical with the rotor) [N·m·s/rad]
        param c_mast = 5900.0;

        /// Torsional stiffness of each interconnect half (estimated: an aluminium tube
        /// 0.1 m by 3 mm over 7 m, half the 45 ft 10 in wingspan [AvMag]) [N·m/rad]
        param k_ic = 8.3e3;
        /// Damping of each interconnect half (estimated) [N·m·s/rad]
        param c_ic = 2.0;
        /// Inertia of each interconnect half (estimated: the same tube) [kg·m²]
        param j_ic = 0.041;

        /// Mesh contact stiffness of every gear pair (estimated: typical spur and bevel
        /// contacts) [N/m]
        param k_mesh = 5.0e8;
        /// Mesh contact damping [N·s/m]
        param c_mesh = 2.0e3;

        /// Tooth count of the input pinion (estimated, in the ratio of the pitch radii) [1]
        param z_in = 20.0;
        /// Tooth count of the bevel gear (estimated, in the ratio of the pitch radii) [1]
        param z_g1 = 50.0;
        /// Tooth count of the spur pinion (estimated, in the ratio of the pitch radii) [1]
        param z_p2 = 24.0;
        /// Tooth count of the spur gear (estimated, in the ratio of the pitch radii) [1]
        param z_g2 = 60.0;
        /// Tooth count of the sun (estimated, in the ratio of the pitch radii) [1]
        param z_s = 24.0;
        /// Tooth count of the ring (estimated, in the ratio of the pitch radii) [1]
        param z_r = 116.0;
        /// Tooth count of the tilt-axis take-off gear (estimated, in the ratio of the pitch radii) [1]
        param z_t = 40.0;
        /// Tooth count of the mid-wing gears (estimated, in the ratio of the pitch radii) [1]
        param z_m = 32.0;

        /// Left rotor torque coefficient, torque = cq·Ω² (the collective) [N·m·s²]
        input cq_l;
        /// Right rotor torque coefficient [N·m·s²]
        input cq_r;
        /// Left engine availability (1 running, 0 failed)
        input avail_l;
        /// Right engine availability
        input avail_r;

        // The rotors first: the state list starts with their speeds (an engine is never
        // faster than its driven side, whose freewheel would then be locked).
        body rotor_l { inertia: j_rot }
        body rotor_r { inertia: j_rot }
        body engine_l { inertia: j_e }
        body input_l { inertia: j_in }
        body gear1_l { inertia: j_g1 }
        body gear2_l { inertia: j_g2 }
        body mast_l { inertia: j_c }
        body tilt_l { inertia: j_t }
        body mid_l { inertia: j_m }
        body mid_r { inertia: j_m }
        body tilt_r { inertia: j_t }
        body engine_r { inertia: j_e }
        body input_r { inertia: j_in }
        body gear1_r { inertia: j_g1 }
        body gear2_r { inertia: j_g2 }
        body mast_r { inertia: j_c }

        governor gov_l: engine_l {
            reference: n_ref, kp: kp, ki: ki, droop: droop,
            min: 0.0, max: p_e / n_ref, availability: avail_l,
        }
        governor gov_r: engine_r {
            reference: n_ref, kp: kp, ki: ki, droop: droop,
            min: 0.0, max: p_e / n_ref, availability: avail_r,
        }
        friction drag_l: engine_l = |w| c_e * w;
        friction drag_r: engine_r = |w| c_e * w;
        freewheel fw_l: engine_l -> input_l;
        freewheel fw_r: engine_r -> input_r;

        mesh bevel_l: input_l(r_in) -> gear1_l(r_g1) {
            teeth: z_in -> z_g1, rigid, compliant { stiffness: k_mesh, damping: c_mesh }
        }
        mesh spur_l: gear1_l(r_p2) -> gear2_l(r_g2) {
            teeth: z_p2 -> z_g2, rigid, compliant { stiffness: k_mesh, damping: c_mesh }
        }
        planetary final_l {
            sun: gear2_l(r_s), ring: ground(r_r), carrier: mast_l,
            planets: 4, planet_inertia: j_p, planet_mass: m_p, teeth: z_s -> z_r,
            rigid,
            compliant { sun_stiffness: k_mesh, ring_stiffness: k_mesh, sun_damping: c_mesh, ring_damping: c_mesh },
        }
        shaft mast_shaft_l: mast_l -> rotor_l { stiffness: k_mast, damping: c_mast }
        friction aero_l: rotor_l = |w| cq_l * w * w.abs();
        mesh tilt_gear_l: input_l(r_in) -> tilt_l(r_t) {
            teeth: z_in -> z_t, rigid, compliant { stiffness: k_mesh, damping: c_mesh }
        }
        chain ic_l[N = 3]: tilt_l -> mid_l { inertia: j_ic / N, stiffness: (N + 1) * k_ic, damping: (N + 1) * c_ic }
        mesh midwing: mid_l(r_m) -> mid_r(r_m) {
            teeth: z_m -> z_m, rigid, compliant { stiffness: k_mesh, damping: c_mesh }
        }
        chain ic_r[N = 3]: mid_r -> tilt_r { inertia: j_ic / N, stiffness: (N + 1) * k_ic, damping: (N + 1) * c_ic }
        mesh tilt_gear_r: input_r(r_in) -> tilt_r(r_t) {
            teeth: z_in -> z_t, rigid, compliant { stiffness: k_mesh, damping: c_mesh }
        }
        mesh bevel_r: input_r(r_in) -> gear1_r(r_g1) {
            teeth: z_in -> z_g1, rigid, compliant { stiffness: k_mesh, damping: c_mesh }
        }
        mesh spur_r: gear1_r(r_p2) -> gear2_r(r_g2) {
            teeth: z_p2 -> z_g2, rigid, compliant { stiffness: k_mesh, damping: c_mesh }
        }
        planetary final_r {
            sun: gear2_r(r_s), ring: ground(r_r), carrier: mast_r,
            planets: 4, planet_inertia: j_p, planet_mass: m_p, teeth: z_s -> z_r,
            rigid,
            compliant { sun_stiffness: k_mesh, ring_stiffness: k_mesh, sun_damping: c_mesh, ring_damping: c_mesh },
        }
        shaft mast_shaft_r: mast_r -> rotor_r { stiffness: k_mast, damping: c_mast }
        friction aero_r: rotor_r = |w| cq_r * w * w.abs();

        /// Left engine speed [rad/s]
        output engine_speed_l = speed(engine_l);
        /// Right engine speed [rad/s]
        output engine_speed_r = speed(engine_r);
        /// Left gearbox input speed [rad/s]
        output input_speed_l = speed(input_l);
        /// Right gearbox input speed [rad/s]
        output input_speed_r = speed(input_r);
        /// Left rotor speed [rad/s]
        output rotor_speed_l = speed(rotor_l);
        /// Right rotor speed [rad/s]
        output rotor_speed_r = speed(rotor_r);
        /// Left engine torque (its governor's) [N·m]
        output engine_torque_l = torque(gov_l);
        /// Right engine torque [N·m]
        output engine_torque_r = torque(gov_r);
        /// Left mast torque [N·m]
        output mast_torque_l = torque(mast_shaft_l);
        /// Right mast torque [N·m]
        output mast_torque_r = torque(mast_shaft_r);
        /// Interconnect torque at the left tilt-axis gearbox, left to right [N·m]
        output interconnect_torque = torque(ic_l_s0);
        /// Torque the left freewheel transmits [N·m]
        output freewheel_torque_l = torque(fw_l);
        /// Torque the right freewheel transmits [N·m]
        output freewheel_torque_r = torque(fw_r);
    }
}
