//! One module per subcommand.

pub mod statics;
