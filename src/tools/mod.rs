//! Whole-trial tools built on the engine, the file readers and the signal pipeline, as
//! biomechanics programs run them.
//!
//! | tool | what |
//! |---|---|
//! | [`inverse_dynamics`] | OpenSim's Inverse Dynamics tool: setup XML (or arguments) → generalized forces per frame → `.sto`/`.csv` |

pub mod inverse_dynamics;
