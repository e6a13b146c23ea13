//! The guides of `docs/` in the repository, rendered here so that they can be read with the API
//! (`cargo doc --open`, docs.rs). Each module below is one file, unchanged; links from one guide
//! to another name the repository's files (`model.md` is [`model`] here, and so on).
//!
//! | guide | for |
//! |---|---|
//! | [`model`] | the gait skeleton: frames, links, joints and signs, the thesis's coordinates, parameters, editing for a patient |
//! | [`conventions`] | OpenSim data → the skeleton's angles and signs, clinical angles |
//! | [`coordinates`] | joint locking, linear coordinates `q = G·z + q0`, the thesis's 6-DOF map |
//! | [`engine`] | spatial algebra, `Model`/`Data`, the algorithms and their conventions |
//! | [`inverse_dynamics`] | the thesis's 10-DOF inverse dynamics and crutch studies |
//! | [`forward_dynamics`] | the thesis's 6-DOF forward dynamics of single support |
//! | [`opensim`] | reading `.osim` files; OpenSim's inverse-dynamics signal pipeline |
//! | [`cli`] | the `gait-dyn` command-line tool |
//! | [`dependencies`] | supported Rust and dependency versions, features, how they were found |
//!
//! The code snippets in the guides are summaries of calls, not complete programs: they are not
//! compiled as doctests (the README's and the crate's front-page examples are).

// The guides are Markdown written for the repository: indented blocks are formulas rather than
// Rust, and bracketed citations like "[13]" are not intra-doc links.
#![allow(rustdoc::invalid_rust_codeblocks, rustdoc::broken_intra_doc_links)]

#[doc = include_str!("../docs/model.md")]
pub mod model {}

#[doc = include_str!("../docs/conventions.md")]
pub mod conventions {}

#[doc = include_str!("../docs/coordinates.md")]
pub mod coordinates {}

#[doc = include_str!("../docs/engine.md")]
pub mod engine {}

#[doc = include_str!("../docs/inverse-dynamics.md")]
pub mod inverse_dynamics {}

#[doc = include_str!("../docs/forward-dynamics.md")]
pub mod forward_dynamics {}

#[doc = include_str!("../docs/opensim.md")]
pub mod opensim {}

#[doc = include_str!("../docs/cli.md")]
pub mod cli {}

#[doc = include_str!("../docs/dependencies.md")]
pub mod dependencies {}
