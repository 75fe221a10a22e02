//! One module per subcommand.

pub mod info;
pub mod errors;
pub mod statics;
