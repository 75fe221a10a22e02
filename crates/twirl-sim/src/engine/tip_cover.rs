//! The planar layout's distal link inside its own fingertip.
//!
//! The planar layout's fingertip is a line collider (a capsule along the
//! bar in rapier3d, a disc in rapier2d) at the distal link's nominal
//! contact, and the distal link's own capsule passes through it. Where
//! the fingertip touches a face, so does the link's capsule, at the same
//! spot: rapier then solves each fingertip contact twice (two more points
//! a finger), which costs a physics step about an eighth of its time and
//! shares the fingertip's load between two colliders of different
//! friction geometry.
//!
//! [`TipCover`] is the region of the distal link's frame that the
//! fingertip covers; each engine's contact modification hook drops the
//! distal link's contacts with the bar that lie in it before the solver
//! sees them (`physics.dedupe_fingertip_contacts`). The link's contacts
//! anywhere else stay: a bar meeting the finger away from its tip is
//! section 4's displaced contact, and the paper's collision "with the
//! finger at an inappropriate location".

use nalgebra::Vector3;
use twirl_core::finger::FingerGeometry;

use crate::hand_setup::HandSetup;

/// How far outside the fingertip's radius a distal-link contact still
/// counts as the fingertip's, m: the link's capsule and the fingertip have
/// the same radius, and a contact point on the link next to the fingertip
/// sits on its surface to rounding and the contact's own depth.
pub(crate) const COVER_MARGIN_M: f32 = 1e-4;

/// The part of a distal link's frame that its fingertip's line collider
/// covers: the points within `radius_m` of the segment through `centre`
/// along `axis`, `half_length_m` either way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TipCover {
    /// The segment's middle, distal link frame, m.
    pub centre: Vector3<f32>,
    /// The segment's unit direction, distal link frame.
    pub axis: Vector3<f32>,
    /// Covered distance from the segment, m (the fingertip's radius and
    /// [`COVER_MARGIN_M`]).
    pub radius_m: f32,
    /// Half the segment's length, m (0 for rapier2d's disc).
    pub half_length_m: f32,
}

impl TipCover {
    /// Whether `point` (distal link frame, m) lies in the cover.
    pub fn covers(&self, point: &Vector3<f32>) -> bool {
        let p = point - self.centre;
        let along = p.dot(&self.axis);
        let across = (p - self.axis * along).norm();
        along.abs() <= self.half_length_m && across <= self.radius_m
    }
}

/// Each finger whose distal link carries a fingertip line besides its own
/// capsule (two colliders in `tip_colliders`, the capsule first): the
/// capsule's collider and its cover, `cover` made from the finger's
/// geometry. A finger with no line (another layout, or no line length)
/// has nothing to cover.
pub(crate) fn covered_links<'a, H: Copy + 'a>(
    setup: &'a HandSetup,
    tip_colliders: impl IntoIterator<Item = &'a [H]> + 'a,
    cover: impl Fn(&FingerGeometry) -> TipCover + 'a,
) -> impl Iterator<Item = (H, TipCover)> + 'a {
    setup
        .geometry
        .fingers
        .iter()
        .zip(tip_colliders)
        .filter_map(move |(finger, colliders)| match colliders {
            [link, _line] => Some((*link, cover(finger))),
            _ => None,
        })
}

/// Defines `CoverHook` in the calling engine's module: `$rapier`'s
/// contact modification hook that drops, from each pair of the bar and a
/// covered distal link, the solver contacts inside the link's
/// [`TipCover`]. `$to_na` turns a point of the link's frame (the engine's
/// vector) into twirl-core's. The two engines' hook types differ, the
/// rule does not.
macro_rules! cover_hook {
    ($rapier:ident, $to_na:expr) => {
        /// The distal links whose fingertip covers part of them, and the
        /// bar they touch (see [`super::tip_cover`]).
        #[derive(Debug, Clone, Default)]
        pub(crate) struct CoverHook {
            /// The bar's collider (`None`: nothing is dropped).
            pub bar: Option<$rapier::prelude::ColliderHandle>,
            /// Each covered distal link's collider and its cover.
            pub covers: Vec<($rapier::prelude::ColliderHandle, super::tip_cover::TipCover)>,
        }

        impl CoverHook {
            /// The hook over the bar's contacts with each `(distal link's
            /// collider, its cover)`, switched on for those colliders.
            pub fn new(
                colliders: &mut $rapier::prelude::ColliderSet,
                bar: $rapier::prelude::ColliderHandle,
                covers: impl IntoIterator<
                    Item = ($rapier::prelude::ColliderHandle, super::tip_cover::TipCover),
                >,
            ) -> Self {
                let covers: Vec<_> = covers.into_iter().collect();
                for (link, _) in &covers {
                    if let Some(c) = colliders.get_mut(*link) {
                        c.set_active_hooks($rapier::prelude::ActiveHooks::MODIFY_SOLVER_CONTACTS);
                    }
                }
                Self {
                    bar: Some(bar),
                    covers,
                }
            }
        }

        impl $rapier::prelude::PhysicsHooks for CoverHook {
            fn modify_solver_contacts(
                &self,
                context: &mut $rapier::prelude::ContactModificationContext,
            ) {
                let Some(bar) = self.bar else { return };
                let (link, link_first) = if context.collider2 == bar {
                    (context.collider1, true)
                } else if context.collider1 == bar {
                    (context.collider2, false)
                } else {
                    return;
                };
                let Some(cover) = self.covers.iter().find(|c| c.0 == link).map(|c| c.1) else {
                    return;
                };
                let Some(pose) = context.colliders.get(link).map(|c| *c.position()) else {
                    return;
                };
                let Some(manifold) = context.rigid_mut() else {
                    return;
                };
                // Inside the hook the anchors are world points.
                manifold.solver_contacts.retain(|c| {
                    let anchor = if link_first { c.anchor1 } else { c.anchor2 };
                    !cover.covers(&$to_na(pose.inverse_transform_point(anchor)))
                });
            }
        }
    };
}
pub(crate) use cover_hook;

#[cfg(test)]
mod tests {
    use super::*;

    fn cover() -> TipCover {
        TipCover {
            centre: Vector3::new(0.06, 0.0, 0.0),
            axis: Vector3::z(),
            radius_m: 0.005 + COVER_MARGIN_M,
            half_length_m: 0.01,
        }
    }

    #[test]
    fn a_point_on_the_fingertips_surface_is_covered() {
        let c = cover();
        assert!(c.covers(&Vector3::new(0.065, 0.0, 0.0)));
        assert!(c.covers(&Vector3::new(0.06, -0.005, 0.009)));
    }

    #[test]
    fn the_link_beyond_the_fingertip_is_not_covered() {
        let c = cover();
        // Along the link, past the fingertip's surface.
        assert!(!c.covers(&Vector3::new(0.03, 0.0, 0.0)));
        // Beside the fingertip, past its end along the bar.
        assert!(!c.covers(&Vector3::new(0.06, 0.005, 0.011)));
        // Just outside the margin.
        assert!(!c.covers(&Vector3::new(0.06 + 0.005 + 2.0 * COVER_MARGIN_M, 0.0, 0.0)));
    }

    #[test]
    fn a_disc_covers_only_its_plane() {
        let c = TipCover {
            half_length_m: 0.0,
            ..cover()
        };
        assert!(c.covers(&Vector3::new(0.06, 0.005, 0.0)));
        assert!(!c.covers(&Vector3::new(0.06, 0.0, 1e-3)));
    }
}
