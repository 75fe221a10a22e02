//! The spherical force servo's maths (section 3, eqs 14-19).
