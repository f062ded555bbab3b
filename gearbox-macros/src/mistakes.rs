//! One error per mistake: each mistake a new user makes in a small train is reported once,
//! with a message that names the fix, and the rest of the train reports nothing. (The
//! spans are checked by the trybuild cases in `tests/ui/`; here the messages and their
//! number, without a compiler.)

use proc_macro2::{TokenStream, TokenTree};

/// A small train with one mistake: `item` replaces the line `@` of the template.
fn train(item: &str) -> TokenStream {
    let src = "krate; pub train t {
        param j1 = 1.0;
        param r1 = 0.02;
        param r2 = 0.04;
        param k = 100.0;
        param c = 0.1;
        input tq;
        body a { inertia: j1 }
        @
        mesh m: a(r1) -> d(r2);
        friction drag: d = |w| c * w;
        damper dd: d -> ground { damping: c }
        shaft s: d -> ground { stiffness: k }
        torque tq -> a;
    }";
    src.replace('@', item).parse().expect("tokens")
}

/// The messages of the `compile_error!`s of an expansion.
fn errors(input: TokenStream) -> Vec<String> {
    let tokens: Vec<TokenTree> = crate::expand(input).into_iter().collect();
    let mut out = Vec::new();
    for w in tokens.windows(3) {
        if let (TokenTree::Ident(i), TokenTree::Punct(p), TokenTree::Group(g)) =
            (&w[0], &w[1], &w[2])
            && i == "compile_error"
            && p.as_char() == '!'
        {
            let lit: syn::LitStr = syn::parse2(g.stream()).expect("a message");
            out.push(lit.value());
        }
    }
    out
}

/// Exactly one error, containing every one of `needles`.
#[track_caller]
fn one_error(input: TokenStream, needles: &[&str]) {
    let errs = errors(input);
    assert_eq!(errs.len(), 1, "{errs:#?}");
    for n in needles {
        assert!(errs[0].contains(n), "{:?} lacks {n:?}", errs[0]);
    }
}

#[test]
fn the_template_is_a_valid_train() {
    assert_eq!(
        errors(train("body d { inertia: j1 }")),
        Vec::<String>::new()
    );
}

#[test]
fn body_without_inertia_is_still_a_body() {
    one_error(
        train("body d { }"),
        &["body `d` has no inertia", "inertia: J"],
    );
}

#[test]
fn equals_for_colon() {
    one_error(
        train("body d { inertia = j1 }"),
        &[
            "expected `:` after `inertia`, found `=`",
            "write `inertia: j1`",
        ],
    );
}

#[test]
fn missing_colon_after_key() {
    one_error(
        train("body d { inertia j1 }"),
        &["expected `:` after `inertia`", "inertia: j1"],
    );
}

#[test]
fn misspelled_keyword_still_declares_its_name() {
    one_error(
        train("bdy d { inertia: j1 }"),
        &["expected one of: `chain`", "did you mean `body`?"],
    );
}

#[test]
fn unrelated_keyword_gets_no_suggestion() {
    let errs = errors(train(
        "body d { inertia: j1 } spring q: a -> d { stiffness: k }",
    ));
    assert_eq!(errs.len(), 1, "{errs:#?}");
    assert!(!errs[0].contains("did you mean"), "{errs:?}");
}

#[test]
fn statement_that_does_not_parse_still_declares_its_name() {
    one_error(
        train("body d inertia: j1"),
        &["expected `{ inertia: J }` after `body d`"],
    );
}

#[test]
fn misspelled_property_is_read_as_meant() {
    one_error(
        train("body d { inertai: j1 }"),
        &[
            "`inertai` is not a property of a body",
            "did you mean `inertia`?",
        ],
    );
    one_error(
        train("body d { inertia: j1 } shaft q: a -> d { stifness: k }"),
        &["did you mean `stiffness`?"],
    );
}

#[test]
fn misspelled_treatment_is_read_as_meant() {
    one_error(
        train(
            "body d { inertia: j1 } mesh q: a(r1) -> d(r2) { complaint { stiffness: k, damping: c } } variant compliant { }",
        ),
        &[
            "unknown mesh treatment `complaint`",
            "did you mean `compliant`?",
        ],
    );
}

#[test]
fn missing_arrow() {
    one_error(
        train("body d { inertia: j1 } mesh q: a(r1) d(r2);"),
        &[
            "expected `->` after `a(r1)`",
            "write `mesh q: a(r1) -> d(r2)`",
        ],
    );
    one_error(
        train("body d { inertia: j1 } shaft q: a d { stiffness: k }"),
        &["expected `->` after `a`", "write `shaft q: a -> d`"],
    );
    one_error(
        train("body d { inertia: j1 } torque tq d;"),
        &["expected `->` after `tq`", "write `torque tq -> d;`"],
    );
}

#[test]
fn missing_colon_after_name() {
    one_error(
        train("body d { inertia: j1 } shaft q a -> d { stiffness: k }"),
        &["expected `:` after the name `q`", "shaft q: …"],
    );
}

#[test]
fn missing_comma() {
    one_error(
        train("body d { inertia: j1 } shaft q: a -> d { stiffness: k damping: c }"),
        &[
            "expected `,` after `stiffness: k`",
            "write `stiffness: k, damping: …`",
        ],
    );
    one_error(
        train(
            "body d { inertia: j1 } mesh q: a(r1) -> d(r2) { rigid compliant { stiffness: k, damping: c } }",
        ),
        &["expected `,` after `rigid`", "write `rigid, compliant`"],
    );
}

#[test]
fn missing_semicolon() {
    one_error(
        train("body d { inertia: j1 } param q = 2.0 input u2; torque u2 -> d;"),
        &[
            "expected `;` at the end of the item",
            "write `param q = 2.0;`",
        ],
    );
}

#[test]
fn missing_semicolon_after_the_last_item() {
    let src = "krate; pub train t {
        param j = 1.0;
        input tq;
        body a { inertia: j }
        torque tq -> a
    }";
    one_error(
        src.parse().unwrap(),
        &["expected `;`", "write `torque tq -> a;`"],
    );
}

#[test]
fn param_with_colon() {
    one_error(
        train("body d { inertia: j1 } param q: 2.0;"),
        &[
            "expected `=` after `q`, found `:`",
            "write `param q = 2.0;`",
        ],
    );
}

#[test]
fn closure_where_a_value_belongs() {
    one_error(
        train("body d { inertia: j1 } damper q: a -> d { damping: |w| c * w }"),
        &[
            "the damping of damper `q` is a value, not a law",
            "a clutch's or brake's `kinetic`",
        ],
    );
    one_error(
        train("body d { inertia: |x| j1 * x }"),
        &["the inertia of body `d` is a value, not a law"],
    );
}

#[test]
fn skipped_torque_is_not_nothing_drives() {
    one_error(
        train("body d { inertia: j1 } torque tq -> d -> a;"),
        &["expected `;`"],
    );
}

#[test]
fn failure_inside_braces_keeps_the_other_errors() {
    // syn would turn the tokens left in the braces into one "unexpected token" for the
    // whole declaration, losing the other statements' errors (and the stubs).
    let errs = errors(train(
        "body d { inertia: j1 3 } shaft q: a -> nowhere { stiffness: k }",
    ));
    assert_eq!(errs.len(), 2, "{errs:#?}");
    assert!(errs[0].contains("expected `,`"), "{errs:?}");
    assert!(
        errs[1].contains("`nowhere` is not a declared body"),
        "{errs:?}"
    );
    let errs = errors(train(
        "body d { inertia: j1 } mesh q: a(r1 r2) -> d(r2); shaft s2: a -> nowhere { stiffness: k }",
    ));
    assert_eq!(errs.len(), 2, "{errs:#?}");
    assert!(
        errs[0].contains("unexpected token after the radius"),
        "{errs:?}"
    );
}

#[test]
fn misspelled_mesh_word() {
    one_error(
        train("body d { inertia: j1 } mesh q: a(r1) -> d(r2) extrenal;"),
        &["did you mean `external`?"],
    );
    one_error(
        train("body d { inertia: j1 } mesh q: a(r1) -> d(r2) torque tq -> d;"),
        &["write `mesh q: a(r1) -> d(r2);`"],
    );
}

#[test]
fn wrong_arrow() {
    one_error(
        train("body d { inertia: j1 } friction f: d => ground = |w| c * w;"),
        &[
            "expected `->` after `d`, found `=>`",
            "write `friction f: d -> ground`",
        ],
    );
}
