//! One planetary reduction stage: the sun driven, the ring fixed, three planets, the carrier
//! driving a load through a flexible shaft. Declared once; `rigid` and `compliant` are the
//! treatments of its planetary set.

gearbox_core::gear_train! {
    /// A planetary reduction stage (ratio 1 + r_r/r_s = 5 at the defaults): torque on the sun,
    /// which runs in a viscous bearing; the ring fixed to the housing; three equally spaced
    /// planets on the carrier; the carrier drives a load through a flexible shaft; the load
    /// turns against linear and quadratic drag. The planets' spin uses their absolute speed
    /// and their orbital mass rides on the carrier.
    pub train planetary {
        /// Sun gear inertia [kg·m²]
        param j_s = 3.0e-4;
        /// Carrier inertia, without the planets [kg·m²]
        param j_c = 4.0e-3;
        /// Inertia of each planet about its own axis [kg·m²]
        param j_p = 6.0e-5;
        /// Mass of each planet [kg]
        param m_p = 0.25;
        /// Sun pitch radius [m]
        param r_s = 0.025;
        /// Ring pitch radius [m]
        param r_r = 0.1;
        /// Pressure angle of the meshes (20°) [rad]
        param alpha = 0.3490658503988659;
        /// Sun–planet mesh stiffness along the line of action [N/m]
        param k_sp = 3.0e8;
        /// Ring–planet mesh stiffness along the line of action [N/m]
        param k_rp = 3.0e8;
        /// Sun–planet mesh damping [N·s/m]
        param c_sp = 400.0;
        /// Ring–planet mesh damping [N·s/m]
        param c_rp = 400.0;
        /// Output shaft stiffness [N·m/rad]
        param k_sh = 2500.0;
        /// Output shaft damping [N·m·s/rad]
        param c_sh = 0.4;
        /// Load inertia [kg·m²]
        param j_l = 0.08;
        /// Sun bearing damping [N·m·s/rad]
        param b_s = 1.0e-4;
        /// Linear load drag [N·m·s/rad]
        param b_l = 0.03;
        /// Quadratic load drag [N·m·s²/rad²]
        param c_l = 1.2e-4;

        /// Sun tooth count (module 2 mm: r_s = m·z_s/2) [1]
        param z_s = 25.0;
        /// Ring tooth count (module 2 mm: r_r = m·z_r/2) [1]
        param z_r = 100.0;

        /// Input torque on the sun [N·m]
        input t_in;

        body sun { inertia: j_s }
        body carrier { inertia: j_c }
        body load { inertia: j_l }

        planetary stage {
            sun: sun(r_s), ring: ground(r_r), carrier: carrier,
            planets: 3, planet_inertia: j_p, planet_mass: m_p,
            teeth: z_s -> z_r,
            rigid,
            compliant {
                sun_stiffness: k_sp, sun_damping: c_sp,
                ring_stiffness: k_rp, ring_damping: c_rp,
                pressure_angle: alpha,
            },
        }
        damper bearing: sun -> ground { damping: b_s }
        shaft shaft: carrier -> load { stiffness: k_sh, damping: c_sh }
        friction drag: load = |w| b_l * w + c_l * w * w.abs();
        torque t_in -> sun;

        /// Twist of the output shaft [rad]
        output shaft_twist = deflection(shaft);
        /// Load speed [rad/s]
        output load_speed = speed(load);
        /// Carrier speed [rad/s]
        output carrier_speed = speed(carrier);

        /// Rolling at both pitch points: one speed for sun, carrier and planets.
        variant rigid { states [speed(sun), deflection(shaft), speed(load)] }
        /// The purely torsional lumped model: every planet its own body, each contact a
        /// spring and damper along the line of action.
        variant compliant {}
    }
}
