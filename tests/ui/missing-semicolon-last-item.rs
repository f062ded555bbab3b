// The last item without its `;`: one error, and no "nothing drives train `t`".
gearbox::gear_train! {
    pub train t {
        param j1 = 1.0;
        input tq;
        body a { inertia: j1 }
        torque tq -> a //~ ERROR
    }
}
fn main() {}
