gearbox::gear_train! {
    pub train t {
        param j = 1.0;
        input tq;
        body case { inertia: j }
        body l { inertia: j }
        body r { inertia: j }
        differential d { case: case, left: l, right: r, open, rigid } //~ ERROR
        torque tq -> case;
    }
}
fn main() {}
