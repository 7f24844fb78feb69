//! The meshes skeletons are drawn with: a tapered octahedron for bones (from y = 0 to y = 1,
//! widest at y = 0.18), an open cylinder for capsule bones (y from 0 to 1, radius 1; the
//! stage closes it with spheres, see `stage::skeleton`) and a low-poly sphere for joints
//! (radius 1).

use glam::Vec3;

use super::gpu_data::Vertex;

pub struct Mesh {
    pub vertices: Vec<Vertex>,
    pub indices: Vec<u16>,
}

/// Where the bone is widest, as a fraction of its length.
const BONE_WAIST: f32 = 0.18;

/// Flat-shaded: each of the 8 faces has its own three vertices and normal.
pub fn bone() -> Mesh {
    let base = Vec3::ZERO;
    let tip = Vec3::Y;
    let ring = [
        Vec3::new(1.0, BONE_WAIST, 0.0),
        Vec3::new(0.0, BONE_WAIST, -1.0),
        Vec3::new(-1.0, BONE_WAIST, 0.0),
        Vec3::new(0.0, BONE_WAIST, 1.0),
    ];
    let mut mesh = Mesh {
        vertices: Vec::with_capacity(24),
        indices: Vec::with_capacity(24),
    };
    for i in 0..4 {
        let (a, b) = (ring[i], ring[(i + 1) % 4]);
        // Counter-clockwise seen from outside.
        for triangle in [[tip, a, b], [base, b, a]] {
            let normal = (triangle[1] - triangle[0])
                .cross(triangle[2] - triangle[0])
                .normalize();
            for corner in triangle {
                mesh.indices.push(mesh.vertices.len() as u16);
                mesh.vertices.push(Vertex {
                    position: corner.to_array(),
                    normal: normal.to_array(),
                });
            }
        }
    }
    mesh
}

/// Sides of the capsule cylinder: round at any size a bone is seen at.
const CYLINDER_SIDES: u16 = 24;

/// The side of a cylinder of radius 1 from y = 0 to y = 1, smooth normals, no ends: a bone
/// instance scales it by the bone's radius across and its length along, which keeps it round
/// (ends on the mesh would be squashed with the length, so spheres close it instead).
pub fn cylinder() -> Mesh {
    let mut mesh = Mesh {
        vertices: Vec::with_capacity(usize::from(CYLINDER_SIDES) * 2),
        indices: Vec::with_capacity(usize::from(CYLINDER_SIDES) * 6),
    };
    for side in 0..CYLINDER_SIDES {
        let angle = f32::from(side) / f32::from(CYLINDER_SIDES) * std::f32::consts::TAU;
        let normal = [angle.cos(), 0.0, angle.sin()];
        for y in [0.0, 1.0] {
            mesh.vertices.push(Vertex {
                position: [normal[0], y, normal[2]],
                normal,
            });
        }
    }
    for side in 0..CYLINDER_SIDES {
        let next = (side + 1) % CYLINDER_SIDES;
        let (bottom, top) = (side * 2, side * 2 + 1);
        let (next_bottom, next_top) = (next * 2, next * 2 + 1);
        // Counter-clockwise seen from outside.
        mesh.indices
            .extend([bottom, next_top, next_bottom, bottom, top, next_top]);
    }
    mesh
}

/// An icosphere: the icosahedron with each face split `subdivisions` times, smooth normals.
pub fn sphere(subdivisions: u32) -> Mesh {
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let mut points: Vec<Vec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| Vec3::new(x, y, z).normalize())
    .collect();
    let mut faces: Vec<[u16; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        let mut midpoints = std::collections::HashMap::new();
        let mut midpoint = |a: u16, b: u16, points: &mut Vec<Vec3>| -> u16 {
            *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                points.push(((points[a as usize] + points[b as usize]) * 0.5).normalize());
                (points.len() - 1) as u16
            })
        };
        let mut next = Vec::with_capacity(faces.len() * 4);
        for [a, b, c] in faces {
            let ab = midpoint(a, b, &mut points);
            let bc = midpoint(b, c, &mut points);
            let ca = midpoint(c, a, &mut points);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        faces = next;
    }
    Mesh {
        vertices: points
            .iter()
            .map(|p| Vertex {
                position: p.to_array(),
                normal: p.to_array(),
            })
            .collect(),
        indices: faces.into_iter().flatten().collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn faces_point_outward(mesh: &Mesh, center: Vec3) {
        for triangle in mesh.indices.chunks(3) {
            let [a, b, c] =
                [0, 1, 2].map(|i| Vec3::from(mesh.vertices[triangle[i] as usize].position));
            let normal = (b - a).cross(c - a);
            assert!(
                normal.dot((a + b + c) / 3.0 - center) > 0.0,
                "a face points inward"
            );
        }
    }

    #[test]
    fn bone_spans_zero_to_one_and_faces_outward() {
        let mesh = bone();
        assert_eq!(mesh.indices.len(), 24);
        let ys: Vec<f32> = mesh.vertices.iter().map(|v| v.position[1]).collect();
        assert_eq!(ys.iter().cloned().fold(f32::MAX, f32::min), 0.0);
        assert_eq!(ys.iter().cloned().fold(f32::MIN, f32::max), 1.0);
        faces_point_outward(&mesh, Vec3::new(0.0, BONE_WAIST, 0.0));
    }

    #[test]
    fn cylinder_is_round_spans_zero_to_one_and_faces_outward() {
        let mesh = cylinder();
        for vertex in &mesh.vertices {
            let [x, y, z] = vertex.position;
            assert!(((x * x + z * z).sqrt() - 1.0).abs() < 1e-5);
            assert!(y == 0.0 || y == 1.0);
        }
        for triangle in mesh.indices.chunks(3) {
            let [a, b, c] =
                [0, 1, 2].map(|i| Vec3::from(mesh.vertices[triangle[i] as usize].position));
            let centroid = (a + b + c) / 3.0;
            let outward = Vec3::new(centroid.x, 0.0, centroid.z);
            assert!(
                (b - a).cross(c - a).dot(outward) > 0.0,
                "a face points inward"
            );
        }
    }

    #[test]
    fn sphere_is_closed_and_round() {
        let mesh = sphere(1);
        assert_eq!(mesh.indices.len(), 80 * 3);
        assert_eq!(mesh.vertices.len(), 42);
        for vertex in &mesh.vertices {
            assert!((Vec3::from(vertex.position).length() - 1.0).abs() < 1e-5);
        }
        faces_point_outward(&mesh, Vec3::ZERO);
    }
}
