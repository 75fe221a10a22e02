//! Planar grasp statics in the polar representation (section 2, eqs 1-13).
