//! Small 3-vector and 3×3 matrix helpers for frames and rotations.

pub type Vec3 = [f64; 3];
/// A frame or rotation: row `i` is axis `i` written in global coordinates, so that
/// `mul_vec(frame, g)` gives the local components of the global vector `g`.
pub type Mat3 = [[f64; 3]; 3];

pub const IDENTITY: Mat3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

pub fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub fn scale(a: Vec3, s: f64) -> Vec3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

pub fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub fn norm(a: Vec3) -> f64 {
    dot(a, a).sqrt()
}

pub fn normalized(a: Vec3) -> Vec3 {
    let n = norm(a);
    if n > 0.0 {
        scale(a, 1.0 / n)
    } else {
        a
    }
}

/// `m v`.
pub fn mul_vec(m: &Mat3, v: Vec3) -> Vec3 {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}

/// `m^T v`.
pub fn mul_transpose_vec(m: &Mat3, v: Vec3) -> Vec3 {
    let mut out = [0.0; 3];
    for (i, row) in m.iter().enumerate() {
        for (o, x) in out.iter_mut().zip(row) {
            *o += x * v[i];
        }
    }
    out
}

/// `a b`.
pub fn mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut out = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    out
}

/// `a b^T`.
pub fn mul_transpose(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut out = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = dot(a[i], b[j]);
        }
    }
    out
}

/// The smallest rotation taking unit vector `a` onto unit vector `b`, as a matrix acting
/// on global vectors (`rotate(R, a) = b`): Rodrigues' formula.
pub fn minimal_rotation(a: Vec3, b: Vec3) -> Mat3 {
    let v = cross(a, b);
    let c = dot(a, b);
    if c < -1.0 + 1e-12 {
        // Opposite vectors: half a turn about any axis normal to `a`.
        let helper = if a[0].abs() < 0.9 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        let k = normalized(cross(a, helper));
        let mut r = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                r[i][j] = 2.0 * k[i] * k[j] - if i == j { 1.0 } else { 0.0 };
            }
        }
        return r;
    }
    let vx = [[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]];
    let vx2 = mul(&vx, &vx);
    let f = 1.0 / (1.0 + c);
    let mut r = IDENTITY;
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] += vx[i][j] + vx2[i][j] * f;
        }
    }
    r
}

/// Frame (rows = axes) turned by the global rotation `r`.
pub fn rotate_frame(r: &Mat3, frame: &Mat3) -> Mat3 {
    [
        mul_vec(r, frame[0]),
        mul_vec(r, frame[1]),
        mul_vec(r, frame[2]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimal_rotation_maps_a_to_b_and_is_orthogonal() {
        let a = normalized([0.1, 0.2, 0.9]);
        let b = normalized([0.5, -0.3, 0.7]);
        let r = minimal_rotation(a, b);
        let rb = mul_vec(&r, a);
        for i in 0..3 {
            assert!((rb[i] - b[i]).abs() < 1e-14);
        }
        let rrt = mul_transpose(&r, &r);
        for i in 0..3 {
            for j in 0..3 {
                let e = if i == j { 1.0 } else { 0.0 };
                assert!((rrt[i][j] - e).abs() < 1e-14);
            }
        }
    }
}
