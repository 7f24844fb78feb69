//! The key light's shadow map: an orthographic projection from the light fitted around
//! everything that casts, and the filter and bias the shaders sample it with.
//!
//! How it works: the caller gives the light's direction and a box holding every caster (the
//! stage passes its bounds over all frames, so the map stays put while a motion plays and
//! edges do not shimmer). The box's eight corners, seen from the light, give the projection's
//! extent and depth range, with a margin so that the soft filter never reads past the map's
//! edge. Receivers outside the box need no room in the map: beside it nothing casts, below it
//! (the floor far from the figure) a receiver is behind every caster, and the shaders compare
//! such points as if on the far plane (`key_light_visibility` in shaders/scene.wgsl).
//! The shadow pass culls front faces, so the map holds the casters' far sides: a lit face is
//! well in front of the depth stored for it, and only a texel-sized normal offset and bias
//! are needed against acne, too little to detach a shadow from its caster.

use glam::{Mat4, Vec2, Vec3};

/// Texels along each side of the shadow map.
pub const SHADOW_MAP_SIZE: u32 = 2048;

pub const SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// How the frame's shadow map is projected and sampled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowMap {
    /// World to the light's clip space (orthographic, depth 0..1).
    pub clip_from_world: Mat4,
    /// The step between PCF taps, in shadow-map uv (5 × 5 taps: the soft edge is about four
    /// steps wide).
    pub filter_step_uv: Vec2,
    /// How far receivers move along their normal before the lookup, in world units.
    pub normal_offset: f32,
    /// Subtracted from a receiver's light depth before comparing (clip units).
    pub depth_bias: f32,
    /// How dark a fully shadowed floor gets (the opacity of black laid over it).
    pub floor_darkness: f32,
}

impl ShadowMap {
    /// A map from the light towards `-light_direction` covering the box `min`..`max` (world
    /// units), with penumbrae about `softness` wide (world units).
    pub fn fitted(light_direction: Vec3, min: Vec3, max: Vec3, softness: f32) -> ShadowMap {
        let towards_light = light_direction.normalize_or(Vec3::Y);
        let center = (min + max) * 0.5;
        let radius = ((max - min).length() * 0.5).max(1e-6);
        // Any up that is not parallel to the light's direction.
        let up = if towards_light.y.abs() > 0.99 {
            Vec3::Z
        } else {
            Vec3::Y
        };
        let light_from_world = Mat4::look_at_rh(center + towards_light * radius * 2.0, center, up);
        let (mut low, mut high) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
        for i in 0..8 {
            let corner = Vec3::new(
                if i & 1 == 0 { min.x } else { max.x },
                if i & 2 == 0 { min.y } else { max.y },
                if i & 4 == 0 { min.z } else { max.z },
            );
            let p = light_from_world.transform_point3(corner);
            low = low.min(p);
            high = high.max(p);
        }
        // Room for the filter beyond the casters, so the map's edge never shows.
        let margin = softness.max(radius * 0.02) * 2.0;
        let (low, high) = (low - Vec3::splat(margin), high + Vec3::splat(margin));
        // The camera looks down -z: depth runs from -high.z (near) to -low.z (far).
        let clip_from_light = Mat4::orthographic_rh(low.x, high.x, low.y, high.y, -high.z, -low.z);
        let extent = (high - low).truncate().max(Vec2::splat(1e-6));
        let texel = extent / SHADOW_MAP_SIZE as f32;
        let depth_range = (high.z - low.z).max(1e-6);
        ShadowMap {
            clip_from_world: clip_from_light * light_from_world,
            // Five taps over the softness, never closer than a texel (bilinear fills between).
            filter_step_uv: (Vec2::splat(softness * 0.25).max(texel)) / extent,
            normal_offset: texel.max_element() * 1.5,
            depth_bias: texel.max_element() / depth_range,
            floor_darkness: 0.6,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn corners(min: Vec3, max: Vec3) -> impl Iterator<Item = Vec3> {
        (0..8).map(move |i| {
            Vec3::new(
                if i & 1 == 0 { min.x } else { max.x },
                if i & 2 == 0 { min.y } else { max.y },
                if i & 4 == 0 { min.z } else { max.z },
            )
        })
    }

    #[test]
    fn every_caster_lands_inside_the_map() {
        let (min, max) = (Vec3::new(-3.0, 0.0, -1.0), Vec3::new(5.0, 1.8, 0.5));
        for light in [Vec3::Y, Vec3::new(0.3, 1.0, 0.5), Vec3::new(-0.8, 0.4, 0.1)] {
            let map = ShadowMap::fitted(light, min, max, 0.02);
            for corner in corners(min, max) {
                let clip = map.clip_from_world.project_point3(corner);
                assert!(
                    clip.x.abs() < 1.0 && clip.y.abs() < 1.0 && (0.0..=1.0).contains(&clip.z),
                    "{corner} lands at {clip} for light {light}"
                );
            }
        }
    }

    #[test]
    fn nearer_the_light_is_smaller_depth() {
        let light = Vec3::new(0.2, 1.0, 0.3).normalize();
        let map = ShadowMap::fitted(light, Vec3::splat(-1.0), Vec3::splat(1.0), 0.05);
        let near = map.clip_from_world.project_point3(light * 0.5);
        let far = map.clip_from_world.project_point3(-light * 0.5);
        assert!(near.z < far.z, "{near} vs {far}");
        // Straight along the light, the point stays put in the map.
        assert!((near.truncate() - far.truncate()).length() < 1e-4);
    }
}
