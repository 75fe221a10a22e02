//! The three-finger spherical force servo (eqs 14-20).
