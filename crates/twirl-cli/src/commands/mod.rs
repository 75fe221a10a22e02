//! One module per subcommand.

pub mod errors;
pub mod info;
pub mod statics;
