//! An engine and a load joined by a friction clutch: the launch and lock-up transient.

gearbox_core::gear_train! {
    /// An engine driving a load through a friction clutch with a kinetic (sliding) and a
    /// static (breakaway) torque capacity; the load carries a constant torque plus viscous
    /// drag. The clutch slips until the speeds meet, then locks while the torque it must
    /// transmit stays within its static capacity.
    pub train clutch_pair {
        /// Engine inertia [kg·m²]
        param j_e = 0.25;
        /// Load inertia [kg·m²]
        param j_l = 1.2;
        /// Kinetic (sliding) torque capacity of the clutch [N·m]
        param t_k = 120.0;
        /// Static (breakaway) torque capacity of the clutch [N·m]
        param t_s = 150.0;
        /// Constant load torque [N·m]
        param t_l0 = 15.0;
        /// Viscous load drag [N·m·s/rad]
        param c_l = 0.4;

        /// Engine torque [N·m]
        input t_e;

        body engine { inertia: j_e }
        body load { inertia: j_l }
        clutch clutch: engine -> load { kinetic: t_k, static: t_s }
        friction load_torque: load = |w| t_l0 + c_l * w;
        torque t_e -> engine;

        /// Engine speed [rad/s]
        output engine_speed = speed(engine);
        /// Load speed [rad/s]
        output load_speed = speed(load);
        /// Torque the clutch transmits, engine to load [N·m]
        output clutch_torque = torque(clutch);
    }
}
