//! The driveline of [`driveline`](crate::driveline) with a friction clutch between the engine
//! and the clutch disc, for a launch: the clutch slips while it is engaged and locks when
//! the engine and the disc turn together. Declared once; `open` and `locked` are the
//! treatments of its differential.

gearbox_core::gear_train! {
    /// A rear-wheel-drive driveline in one gear, launched through a friction clutch: the
    /// engine drives the clutch disc through the clutch's friction faces (capacity
    /// proportional to the engagement input, 0 open to 1 closed), the disc drives the
    /// gearbox input through the torsional damper spring; the rest is the `driveline` model.
    pub train launch {
        /// Engine inertia [kg·m²]
        param j_e = 0.2;
        /// Engine friction [N·m·s/rad]
        param b_e = 0.02;
        /// Clutch disc inertia [kg·m²]
        param j_cd = 0.01;
        /// Kinetic (sliding) torque capacity of the fully engaged clutch [N·m]
        param t_cmax = 250.0;
        /// Static over kinetic capacity of the clutch faces [-]
        param c_static = 1.25;
        /// Clutch damper spring stiffness [N·m/rad]
        param k_c = 1000.0;
        /// Clutch damper damping [N·m·s/rad]
        param c_c = 2.0;
        /// Gearbox input gear inertia [kg·m²]
        param j_g1 = 0.005;
        /// Gearbox input gear radius [m]
        param r_1 = 0.03;
        /// Gearbox output gear inertia [kg·m²]
        param j_g2 = 0.003;
        /// Gearbox output gear radius [m]
        param r_2 = 0.05;
        /// Propeller shaft stiffness [N·m/rad]
        param k_p = 10000.0;
        /// Propeller shaft damping [N·m·s/rad]
        param c_p = 1.0;
        /// Final-drive pinion inertia [kg·m²]
        param j_fp = 0.002;
        /// Final-drive pinion radius [m]
        param r_fp = 0.025;
        /// Differential case with its ring gear [kg·m²]
        param j_d = 0.05;
        /// Ring gear radius [m]
        param r_fr = 0.0975;
        /// Inertia of each side gear [kg·m²]
        param j_sg = 0.002;
        /// Left half-shaft stiffness [N·m/rad]
        param k_hl = 5000.0;
        /// Right half-shaft stiffness [N·m/rad]
        param k_hr = 5000.0;
        /// Half-shaft damping [N·m·s/rad]
        param c_h = 0.5;
        /// Inertia of each wheel [kg·m²]
        param j_w = 1.2;
        /// Tyre torsional stiffness [N·m/rad]
        param k_t = 20000.0;
        /// Tyre damping [N·m·s/rad]
        param c_t = 450.0;
        /// Vehicle inertia at the wheels, mass × wheel radius² [kg·m²]
        param j_v = 135.0;
        /// Rolling resistance [N·m·s/rad]
        param c_r = 0.5;
        /// Air resistance [N·m·s²/rad²]
        param c_a = 0.0107;

        /// Engine torque [N·m]
        input t_e;
        /// Clutch engagement, 0 open to 1 fully closed [-]
        input engage;

        body engine { inertia: j_e }
        body clutch_disc { inertia: j_cd }
        body g_in { inertia: j_g1 }
        body g_out { inertia: j_g2 }
        body fd_pinion { inertia: j_fp }
        body case { inertia: j_d }
        body side_l { inertia: j_sg }
        body side_r { inertia: j_sg }
        body wheel_l { inertia: j_w }
        body wheel_r { inertia: j_w }
        body vehicle { inertia: j_v }

        damper engine_friction: engine -> ground { damping: b_e }
        clutch clutch: engine -> clutch_disc {
            kinetic: t_cmax * engage,
            static: c_static * t_cmax * engage,
        }
        shaft damper_spring: clutch_disc -> g_in { stiffness: k_c, damping: c_c }
        mesh gear: g_in(r_1) -> g_out(r_2);
        shaft propshaft: g_out -> fd_pinion { stiffness: k_p, damping: c_p }
        mesh final_drive: fd_pinion(r_fp) -> case(r_fr);
        differential diff { case: case, left: side_l, right: side_r, open, locked }
        shaft half_l: side_l -> wheel_l { stiffness: k_hl, damping: c_h }
        shaft half_r: side_r -> wheel_r { stiffness: k_hr, damping: c_h }
        shaft tyre_l: wheel_l -> vehicle { stiffness: k_t, damping: c_t }
        shaft tyre_r: wheel_r -> vehicle { stiffness: k_t, damping: c_t }
        friction road: vehicle = |w| c_r * w + c_a * w * w.abs();
        torque t_e -> engine;

        /// Twist of the left half shaft [rad]
        output halfshaft_twist_left = deflection(half_l);
        /// Twist of the right half shaft [rad]
        output halfshaft_twist_right = deflection(half_r);
        /// Vehicle speed at the wheels, v/r_wheel [rad/s]
        output vehicle_speed = speed(vehicle);
        /// Left minus right wheel speed [rad/s]
        output wheel_speed_difference = speed(wheel_l) - speed(wheel_r);
        /// Engine speed [rad/s]
        output engine_speed = speed(engine);
        /// Clutch slip, engine minus disc [rad/s]
        output clutch_slip = speed(engine) - speed(clutch_disc);
        /// Torque through the clutch faces [N·m]
        output clutch_torque = torque(clutch);

        /// The open differential: the case turns at the mean of the side gears.
        variant open {}
        /// The locked differential: the half shafts, tyres and vehicle close a loop.
        variant locked {}
    }
}
