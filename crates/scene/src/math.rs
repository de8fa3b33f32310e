//! Small f64 vector and matrix helpers with OpenGL's conventions (column vectors, `M·v`).

pub type V3 = [f64; 3];
/// A 4×4 matrix, row-major storage, acting on column vectors.
pub type M4 = [[f64; 4]; 4];

pub fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
pub fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub fn scale(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}
pub fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
pub fn length(a: V3) -> f64 {
    dot(a, a).sqrt()
}
/// `a / |a|`, or `None` for a zero or non-finite vector.
pub fn normalize(a: V3) -> Option<V3> {
    let l = length(a);
    if l > 0.0 && l.is_finite() {
        Some(scale(a, 1.0 / l))
    } else {
        None
    }
}

pub fn identity() -> M4 {
    let mut m = [[0.0; 4]; 4];
    for (i, row) in m.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    m
}

pub fn mul(a: &M4, b: &M4) -> M4 {
    let mut m = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            m[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    m
}

/// `M·(p, 1)`, all four homogeneous components (inlined: the object stage's set-up calls it
/// per vertex).
#[inline]
pub fn mul_h(m: &M4, p: V3) -> [f64; 4] {
    let mut r = [0.0; 4];
    for (i, ri) in r.iter_mut().enumerate() {
        *ri = m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3];
    }
    r
}

/// An affine point transform (the last row of `m` is `0 0 0 1`).
pub fn mul_point(m: &M4, p: V3) -> V3 {
    let r = mul_h(m, p);
    [r[0], r[1], r[2]]
}

pub fn translate(t: V3) -> M4 {
    let mut m = identity();
    m[0][3] = t[0];
    m[1][3] = t[1];
    m[2][3] = t[2];
    m
}

pub fn scaling(s: V3) -> M4 {
    let mut m = identity();
    m[0][0] = s[0];
    m[1][1] = s[1];
    m[2][2] = s[2];
    m
}

/// `glRotate(degrees, axis)` for a unit coordinate axis (0 = x, 1 = y, 2 = z), right-handed.
pub fn rotate_axis(degrees: f64, axis: usize) -> M4 {
    let (s, c) = degrees.to_radians().sin_cos();
    let mut m = identity();
    let (i, j) = match axis {
        0 => (1, 2),
        1 => (2, 0),
        _ => (0, 1),
    };
    m[i][i] = c;
    m[i][j] = -s;
    m[j][i] = s;
    m[j][j] = c;
    m
}

/// `gluLookAt(eye, target, up)`: the view matrix.
pub fn look_at(eye: V3, target: V3, up: V3) -> Option<M4> {
    let f = normalize(sub(target, eye))?;
    let s = normalize(cross(f, up))?;
    let u = cross(s, f);
    Some([
        [s[0], s[1], s[2], -dot(s, eye)],
        [u[0], u[1], u[2], -dot(u, eye)],
        [-f[0], -f[1], -f[2], dot(f, eye)],
        [0.0, 0.0, 0.0, 1.0],
    ])
}

/// `gluPerspective(fov_y, aspect, near, far)`: the projection matrix.
pub fn perspective(fov_y_degrees: f64, aspect: f64, near: f64, far: f64) -> M4 {
    let f = 1.0 / (fov_y_degrees.to_radians() / 2.0).tan();
    [
        [f / aspect, 0.0, 0.0, 0.0],
        [0.0, f, 0.0, 0.0],
        [
            0.0,
            0.0,
            (far + near) / (near - far),
            2.0 * far * near / (near - far),
        ],
        [0.0, 0.0, -1.0, 0.0],
    ]
}

/// The inverse transpose of the upper 3×3 block (the normal matrix), or `None` if singular.
pub fn normal_matrix(m: &M4) -> Option<[[f64; 3]; 3]> {
    let a = |i: usize, j: usize| m[i][j];
    let det = a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1))
        - a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0))
        + a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
    if det.abs() < 1e-300 || !det.is_finite() {
        return None;
    }
    // Cofactor matrix / det = inverse transpose.
    let mut n = [[0.0; 3]; 3];
    for (i, row) in n.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
            let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
            *x = (a(i1, j1) * a(i2, j2) - a(i1, j2) * a(i2, j1)) / det;
        }
    }
    Some(n)
}

pub fn mul3(n: &[[f64; 3]; 3], v: V3) -> V3 {
    [dot(n[0], v), dot(n[1], v), dot(n[2], v)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn look_at_maps_eye_to_origin_and_target_to_minus_z() {
        let v = look_at([1.0, 2.0, 3.0], [1.0, 2.0, 0.0], [0.0, 1.0, 0.0]).unwrap();
        let e = mul_point(&v, [1.0, 2.0, 3.0]);
        assert!(length(e) < 1e-12);
        let t = mul_point(&v, [1.0, 2.0, 0.0]);
        assert!((t[2] + 3.0).abs() < 1e-12 && t[0].abs() < 1e-12);
    }

    #[test]
    fn perspective_maps_near_and_far_to_minus_one_and_one() {
        let p = perspective(90.0, 1.0, 1.0, 10.0);
        let n = mul_h(&p, [0.0, 0.0, -1.0]);
        let f = mul_h(&p, [0.0, 0.0, -10.0]);
        assert!((n[2] / n[3] + 1.0).abs() < 1e-12);
        assert!((f[2] / f[3] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn normal_matrix_of_nonuniform_scale() {
        let n = normal_matrix(&scaling([2.0, 1.0, 1.0])).unwrap();
        assert_eq!(mul3(&n, [1.0, 0.0, 0.0]), [0.5, 0.0, 0.0]);
        assert!(normal_matrix(&scaling([0.0, 1.0, 1.0])).is_none());
    }

    #[test]
    fn rotate_is_right_handed() {
        let p = mul_point(&rotate_axis(90.0, 2), [1.0, 0.0, 0.0]);
        assert!((p[1] - 1.0).abs() < 1e-12 && p[0].abs() < 1e-12);
        let p = mul_point(&rotate_axis(90.0, 1), [0.0, 0.0, 1.0]);
        assert!((p[0] - 1.0).abs() < 1e-12);
    }
}
