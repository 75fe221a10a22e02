//! One module per subcommand.

pub mod config;
pub mod errors;
pub mod info;
pub mod layout;
pub mod sim;
pub mod statics;
pub mod sweep;
