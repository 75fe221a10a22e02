//! Force errors from cylindrical fingertips and unknown contact location (section 4, eqs 21-22).
