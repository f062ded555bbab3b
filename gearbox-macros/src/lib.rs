//! # gearbox-macros
//!
//! The `gear_train!` proc macro of gearbox. A gear train declared in Rust source goes
//! through four phases:
//!
//! 1. **parse** (`ast.rs`, `parse/`; `chain.rs` then unrolls each `chain` into ordinary
//!    bodies and shafts): syntax only, spans kept;
//! 2. **resolve** (`resolve/`): every name looked up once into the resolved train of
//!    `model.rs`, treatments as what they contribute (constraint rows, contact springs);
//! 3. **derive** (`derive/`, with `linalg.rs`): per variant, constraint blocks with their
//!    independent speeds and `Ω = Tν`, a basis of independent deflections, the states and the
//!    outputs in them; **check** (`check.rs`): one function per rule over what the first
//!    phases recorded;
//! 4. **expand** (`expand/`): straight-line Rust generic over the scalar type, which cannot
//!    fail; a declaration with errors still emits its types (`fallback.rs`).
//!
//! Users write it as `gearbox::gear_train!` (or `gearbox_core::gear_train!`), which passes
//! the crate path (`$crate`) to [`gear_train_impl`]. The grammar reference, `grammar.md` in
//! this crate, is the documentation of that `gear_train!` (in gearbox-core, re-exported by
//! the facade), where its examples run as doctests; the mathematics of the derivation is
//! `docs/mathematics.md` in the repository.
//!
//! ```
//! gearbox_core::gear_train! {
//!     /// One inertia on a spring to ground.
//!     pub train spring {
//!         param j = 0.2;
//!         param k = 500.0;
//!         input t;
//!         body rotor { inertia: j }
//!         shaft s: rotor -> ground { stiffness: k }
//!         torque t -> rotor;
//!         output angle = angle(rotor);
//!     }
//! }
//! use gearbox_core::Model;
//! assert_eq!(spring::Default::STATES, ["speed(rotor)", "deflection(s)"]);
//! // dΩ/dt = (t − k·θ)/j at θ = 0.01, Ω = 0, t = 1: (1 − 5)/0.2 = −20.
//! assert_eq!(spring::Default.rhs(&[0.2, 500.0], &[0.0, 0.01], &[1.0]), [-20.0, 0.0]);
//! ```

mod ast;
mod chain;
mod check;
mod ctxt;
mod derive;
mod expand;
mod expr;
mod fallback;
mod linalg;
mod model;
mod parse;
mod resolve;
mod suggest;
mod sym;

use proc_macro2::TokenStream;

/// The expansion as an ordinary function, so it can be unit tested.
fn expand(input: TokenStream) -> TokenStream {
    let mut input: ast::Input = match syn::parse2(input) {
        Ok(i) => i,
        Err(e) => return e.to_compile_error(),
    };
    chain::unroll(&mut input.train);
    let cx = ctxt::Ctxt::new();
    let train = resolve::resolve(&input, &cx);
    check::train(&train, &input.train, &cx);
    let variants = if cx.has_errors() {
        None
    } else {
        match derive::derive(&train) {
            Ok(v) => Some(v),
            Err(problems) => {
                check::problems(&problems, &cx);
                None
            }
        }
    };
    match (cx.check(), variants) {
        (Ok(()), Some(variants)) => expand::train(&train, &variants),
        (Err(e), _) => {
            let mut out = e.to_compile_error();
            out.extend(fallback::stubs(&train));
            out
        }
        (Ok(()), None) => TokenStream::new(),
    }
}

/// The expansion behind `gear_train!`: its input is the path to gearbox-core as the
/// `macro_rules!` wrapper passes it (`$crate`; the generated code names everything through
/// its hidden `__private` module), a `;`, then the declaration. Write `gearbox::gear_train!`
/// or `gearbox_core::gear_train!`, whose documentation is the grammar (`grammar.md`).
#[proc_macro]
pub fn gear_train_impl(input: proc_macro::TokenStream) -> proc_macro::TokenStream {
    expand(input.into()).into()
}

#[cfg(test)]
mod mistakes;
