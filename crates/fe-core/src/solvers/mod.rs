//! `LinearSolver` adapters, each behind its cargo feature (`faer`, `sprs`; both on by
//! default): faer's supernodal sparse LDLᵀ (direct, the default) and LU (non-symmetric
//! tangents), and a Jacobi-preconditioned conjugate-gradient solver on sprs matrices
//! (iterative). Only the app's wiring names one.

#[cfg(feature = "faer")]
mod faer_ldlt;
#[cfg(feature = "faer")]
mod faer_lu;
#[cfg(feature = "faer")]
mod ldlt_block;
#[cfg(feature = "sprs")]
mod sprs_pcg;
#[cfg(feature = "faer")]
pub mod subtree_split;
#[cfg(feature = "faer")]
mod symmetric_part_gmres;
#[cfg(feature = "faer")]
mod two_way;

#[cfg(feature = "faer")]
pub use faer_ldlt::FaerLdlt;
#[cfg(feature = "faer")]
pub use faer_lu::FaerLu;
#[cfg(feature = "sprs")]
pub use sprs_pcg::SprsPcg;
#[cfg(feature = "faer")]
pub use symmetric_part_gmres::SymmetricPartGmres;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear_solver::{relative_residual, LinearSolver};
    use crate::sparse::CscMatrix;

    #[cfg(any(feature = "faer", feature = "sprs"))]
    /// 1D Laplacian with a Dirichlet-like diagonal shift: SPD, tridiagonal.
    fn laplacian(n: usize, shift: f64) -> CscMatrix {
        let mut pairs = Vec::new();
        for i in 0..n {
            pairs.push((i, i));
            if i > 0 {
                pairs.push((i - 1, i));
                pairs.push((i, i - 1));
            }
        }
        let mut a = CscMatrix::from_pattern(n, &pairs);
        for i in 0..n {
            let k = a.position(i, i).unwrap();
            a.values[k] = 2.0 + shift;
            if i > 0 {
                let k = a.position(i - 1, i).unwrap();
                a.values[k] = -1.0;
                let k = a.position(i, i - 1).unwrap();
                a.values[k] = -1.0;
            }
        }
        a
    }

    #[cfg(any(feature = "faer", feature = "sprs"))]
    fn check_solver(solver: &mut dyn LinearSolver, tol: f64) {
        let n = 200;
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.1).sin()).collect();
        for shift in [0.01, 1.0] {
            let a = laplacian(n, shift);
            solver.factorize(&a).unwrap();
            let mut x = vec![0.0; n];
            solver.solve(&b, &mut x).unwrap();
            let r = relative_residual(&a, &b, &x);
            assert!(r < tol, "{}: residual {r}", solver.name());
        }
    }

    #[cfg(feature = "faer")]
    #[test]
    fn faer_ldlt_works() {
        check_solver(&mut FaerLdlt::default(), 1e-12);
    }

    #[cfg(feature = "faer")]
    #[test]
    fn faer_lu_works() {
        check_solver(&mut FaerLu::default(), 1e-12);
        // A non-symmetric matrix.
        let mut a = laplacian(50, 1.0);
        let k = a.position(0, 1).unwrap();
        a.values[k] = -0.3;
        let mut s = FaerLu::default();
        s.factorize(&a).unwrap();
        let b: Vec<f64> = (0..50).map(|i| i as f64).collect();
        let mut x = vec![0.0; 50];
        s.solve(&b, &mut x).unwrap();
        assert!(relative_residual(&a, &b, &x) < 1e-12);
    }

    #[cfg(feature = "sprs")]
    #[test]
    fn sprs_pcg_works() {
        check_solver(&mut SprsPcg::new(1e-10, 10_000), 1e-9);
    }

    #[cfg(all(feature = "faer", feature = "sprs"))]
    #[test]
    fn solvers_handle_errors() {
        let mut s = FaerLdlt::default();
        let mut x = vec![0.0; 3];
        assert!(s.solve(&[1.0, 2.0, 3.0], &mut x).is_err());
        // A singular matrix is an error at the factorisation or, at the latest, at the solve.
        let mut singular = laplacian(3, 0.0);
        singular.values.iter_mut().for_each(|v| *v = 0.0);
        assert!(s.factorize(&singular).is_err() || s.solve(&[1.0, 2.0, 3.0], &mut x).is_err());
        let mut p = SprsPcg::new(1e-14, 2);
        let a = laplacian(100, 0.0);
        p.factorize(&a).unwrap();
        let mut x = vec![0.0; 100];
        assert!(matches!(
            p.solve(&vec![1.0; 100], &mut x),
            Err(crate::SolverError::NotConverged { .. })
        ));
    }
}
