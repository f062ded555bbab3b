gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        input tq;
        body a { inertia: j }
        torque tm -> a; //~ ERROR
        torque tq -> a;
    }
}
fn main() {}
