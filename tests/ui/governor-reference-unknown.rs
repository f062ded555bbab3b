gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        input load;
        body hub { inertia: j }
        torque load -> hub;
        governor gov: hub { reference: w_set, kp: 2.0, ki: 1.0 } //~ ERROR
    }
}
fn main() {}
