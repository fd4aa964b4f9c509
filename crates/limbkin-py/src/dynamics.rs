//! Dynamics methods of `limbkin.Robot` (a second `#[pymethods]` block): every function
//! takes `q` (and `qd`, `qdd`, `tau`) of shape (dof,) or (B, dof) and returns a leading
//! batch axis for batches. `f_ext`: dict frame name → wrench `[fx, fy, fz, nx, ny, nz]`
//! (shape (6,) or (B, 6)), the wrench the environment applies, given in `f_ext_reference`
//! ("local": frame axes, "local_world_aligned": base axes, both about the frame origin;
//! "world": base axes about the base origin).

use crate::errors::IntoPy;
use crate::robot::{reference, Robot};
use limbkin_core::algo::aba::{aba, forward_dynamics, minv};
use limbkin_core::algo::cholesky::minv_cholesky;
use limbkin_core::algo::coriolis::{coriolis_matrix, lagrange_torques};
use limbkin_core::algo::crba::crba;
use limbkin_core::algo::energy::{kinetic_energy, kinetic_energy_per_body, potential_energy};
use limbkin_core::algo::passive::passive_torques;
use limbkin_core::algo::rnea::{
    gravity_torques, joint_reaction_wrenches, nonlinear_effects, rnea, static_torques,
};
use limbkin_core::{Force, Reference};
use nalgebra::DMatrix;
use numpy::{PyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

fn write_square(m: &DMatrix<f64>, out: &mut [f64]) {
    let n = m.nrows();
    for r in 0..n {
        for c in 0..n {
            out[r * n + c] = m[(r, c)];
        }
    }
}

/// A 0-d result becomes a Python float.
fn scalar_or_array<'py>(a: Bound<'py, PyArrayDyn<f64>>) -> PyResult<Bound<'py, PyAny>> {
    if a.ndim() == 0 {
        a.call_method0("item")
    } else {
        Ok(a.into_any())
    }
}

impl Robot {
    /// `aba` (rigid bodies) or `forward_dynamics` (with passive joint forces), batched.
    fn forward<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        f_ext: Option<&Bound<'py, PyAny>>,
        f_ext_reference: &str,
        out: Option<&Bound<'py, PyAny>>,
        with_passive: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let w = self.wrenches(f_ext, f_ext_reference)?;
        let item = [self.model.dof()];
        self.per_row(
            py,
            q,
            &[(qd, "qd"), (tau, "tau")],
            w.as_ref(),
            &item,
            out,
            |m, ws, x, row| {
                let qdd = if with_passive {
                    forward_dynamics(m, ws, x.q, x.a, x.b, x.f_ext)?
                } else {
                    aba(m, ws, x.q, x.a, x.b, x.f_ext)?
                };
                row.copy_from_slice(qdd.as_slice());
                Ok(())
            },
        )
    }
}

#[pymethods]
impl Robot {
    /// rnea(q, qd, qdd, f_ext=None, f_ext_reference="local", out=None) -> (dof,) or (B, dof)
    ///
    /// Inverse dynamics τ = M(q) q̈ + C(q, q̇) q̇ + g(q) − Σ Jᵀ f_ext (recursive Newton–Euler).
    #[pyo3(signature = (q, qd, qdd, f_ext=None, f_ext_reference="local", out=None))]
    fn rnea<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
        f_ext: Option<&Bound<'py, PyAny>>,
        f_ext_reference: &str,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let w = self.wrenches(f_ext, f_ext_reference)?;
        self.per_row(
            py,
            q,
            &[(qd, "qd"), (qdd, "qdd")],
            w.as_ref(),
            &[self.model.dof()],
            out,
            |m, ws, x, row| {
                row.copy_from_slice(rnea(m, ws, x.q, x.a, x.b, x.f_ext)?.as_slice());
                Ok(())
            },
        )
    }

    /// gravity_torques(q, out=None) -> (dof,) or (B, dof): g(q), the torques holding the arm still.
    #[pyo3(signature = (q, out=None))]
    fn gravity_torques<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.per_row(
            py,
            q,
            &[],
            None,
            &[self.model.dof()],
            out,
            |m, ws, x, row| {
                row.copy_from_slice(gravity_torques(m, ws, x.q)?.as_slice());
                Ok(())
            },
        )
    }

    /// nonlinear_effects(q, qd, out=None) -> (dof,) or (B, dof): h = C(q, q̇) q̇ + g(q).
    #[pyo3(signature = (q, qd, out=None))]
    fn nonlinear_effects<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.per_row(
            py,
            q,
            &[(qd, "qd")],
            None,
            &[self.model.dof()],
            out,
            |m, ws, x, row| {
                row.copy_from_slice(nonlinear_effects(m, ws, x.q, x.a)?.as_slice());
                Ok(())
            },
        )
    }

    /// static_torques(q, f_ext=None, f_ext_reference="local", out=None) -> (dof,) or (B, dof)
    ///
    /// τ = g(q) − Σ Jᵀ f_ext: the torques holding the arm still against gravity and the wrenches.
    #[pyo3(signature = (q, f_ext=None, f_ext_reference="local", out=None))]
    fn static_torques<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        f_ext: Option<&Bound<'py, PyAny>>,
        f_ext_reference: &str,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let w = self.wrenches(f_ext, f_ext_reference)?;
        self.per_row(
            py,
            q,
            &[],
            w.as_ref(),
            &[self.model.dof()],
            out,
            |m, ws, x, row| {
                row.copy_from_slice(static_torques(m, ws, x.q, x.f_ext)?.as_slice());
                Ok(())
            },
        )
    }

    /// mass_matrix(q, out=None) -> (dof, dof) or (B, dof, dof): M(q) by CRBA, full and symmetric.
    #[pyo3(signature = (q, out=None))]
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.model.dof();
        self.per_row(py, q, &[], None, &[n, n], out, |m, ws, x, row| {
            write_square(crba(m, ws, x.q)?, row);
            Ok(())
        })
    }

    /// minv(q, method="aba", out=None) -> (dof, dof) or (B, dof, dof): M(q)⁻¹.
    ///
    /// `method`: "aba" (the ABA-based algorithm, no factorization) or "cholesky" (CRBA + Cholesky).
    #[pyo3(signature = (q, method="aba", out=None))]
    fn minv<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        method: &str,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.model.dof();
        let cholesky = match method {
            "aba" => false,
            "cholesky" => true,
            other => {
                return Err(PyValueError::new_err(format!(
                    "method: expected \"aba\" or \"cholesky\", got {other:?}"
                )))
            }
        };
        self.per_row(py, q, &[], None, &[n, n], out, |m, ws, x, row| {
            write_square(
                if cholesky {
                    minv_cholesky(m, ws, x.q)?
                } else {
                    minv(m, ws, x.q)?
                },
                row,
            );
            Ok(())
        })
    }

    /// coriolis_matrix(q, qd, out=None) -> (dof, dof) or (B, dof, dof)
    ///
    /// C(q, q̇) in Christoffel form: C q̇ = h − g and Ṁ − 2C is skew-symmetric.
    #[pyo3(signature = (q, qd, out=None))]
    fn coriolis_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.model.dof();
        self.per_row(py, q, &[(qd, "qd")], None, &[n, n], out, |m, ws, x, row| {
            write_square(coriolis_matrix(m, ws, x.q, x.a)?, row);
            Ok(())
        })
    }

    /// kinetic_energy_per_link(q, qd, out=None) -> (dof,) or (B, dof)
    ///
    /// Entry k: ½ m v_cg² + ½ ω·I_cg ω of the body moved by joint k+1 (its link and
    /// everything rigidly attached to it); the entries sum to `kinetic_energy`.
    #[pyo3(signature = (q, qd, out=None))]
    fn kinetic_energy_per_link<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.per_row(
            py,
            q,
            &[(qd, "qd")],
            None,
            &[self.model.dof()],
            out,
            |m, ws, x, row| {
                kinetic_energy_per_body(m, ws, x.q, x.a, row)?;
                Ok(())
            },
        )
    }

    /// kinetic_energy(q, qd) -> float or (B,): T = ½ q̇ᵀ M(q) q̇ = Σ ½ m v_cg² + ½ ω·I_cg ω.
    fn kinetic_energy<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        scalar_or_array(
            self.per_row(py, q, &[(qd, "qd")], None, &[], None, |m, ws, x, row| {
                row[0] = kinetic_energy(m, ws, x.q, x.a)?;
                Ok(())
            })?,
        )
    }

    /// potential_energy(q) -> float or (B,): V = −Σ m g·c (= Σ m g z for gravity along −z).
    fn potential_energy<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        scalar_or_array(self.per_row(py, q, &[], None, &[], None, |m, ws, x, row| {
            row[0] = potential_energy(m, ws, x.q)?;
            Ok(())
        })?)
    }

    /// lagrange_torques(q, qd, qdd, out=None) -> (dof,) or (B, dof): M q̈ + C q̇ + g from M, C, g.
    #[pyo3(signature = (q, qd, qdd, out=None))]
    fn lagrange_torques<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.per_row(
            py,
            q,
            &[(qd, "qd"), (qdd, "qdd")],
            None,
            &[self.model.dof()],
            out,
            |m, ws, x, row| {
                row.copy_from_slice(lagrange_torques(m, ws, x.q, x.a, x.b)?.as_slice());
                Ok(())
            },
        )
    }

    /// aba(q, qd, tau, f_ext=None, f_ext_reference="local", out=None) -> (dof,) or (B, dof)
    ///
    /// Forward dynamics q̈ = M⁻¹ (τ − h + Σ Jᵀ f_ext) by the articulated-body algorithm
    /// (rigid bodies and armature, as Pinocchio's aba; `forward_dynamics` adds the joints'
    /// damping, friction and springs).
    #[pyo3(signature = (q, qd, tau, f_ext=None, f_ext_reference="local", out=None))]
    fn aba<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        f_ext: Option<&Bound<'py, PyAny>>,
        f_ext_reference: &str,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.forward(py, q, qd, tau, f_ext, f_ext_reference, out, false)
    }

    /// forward_dynamics(q, qd, tau, f_ext=None, f_ext_reference="local", out=None) -> (dof,) or (B, dof)
    ///
    /// `aba` plus the joints' passive forces (damping, Coulomb friction, springs) when the
    /// model has them: q̈ = M⁻¹ (τ + τ_passive − h + Σ Jᵀ f_ext). Equals `aba` otherwise.
    #[pyo3(signature = (q, qd, tau, f_ext=None, f_ext_reference="local", out=None))]
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        f_ext: Option<&Bound<'py, PyAny>>,
        f_ext_reference: &str,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.forward(py, q, qd, tau, f_ext, f_ext_reference, out, true)
    }

    /// joint_reaction_wrenches(q, qd, qdd, f_ext=None, f_ext_reference="local", reference="local", out=None)
    /// -> (dof, 6) or (B, dof, 6)
    ///
    /// Row k: the wrench `[f; n]` joint k+1 transmits from its parent body to its child body
    /// (joint reaction force and moment). `reference`: "local" (joint frame, about its
    /// origin; Pinocchio's data.f), "local_world_aligned" (base axes, about the joint
    /// origin) or "world" (base axes, about the base origin).
    #[pyo3(signature = (q, qd, qdd, f_ext=None, f_ext_reference="local", reference="local", out=None))]
    fn joint_reaction_wrenches<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
        f_ext: Option<&Bound<'py, PyAny>>,
        f_ext_reference: &str,
        reference: &str,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let w = self.wrenches(f_ext, f_ext_reference)?;
        let r: Reference = self::reference(reference)?;
        let n = self.model.dof();
        self.per_row(
            py,
            q,
            &[(qd, "qd"), (qdd, "qdd")],
            w.as_ref(),
            &[n, 6],
            out,
            |m, ws, x, row| {
                rnea(m, ws, x.q, x.a, x.b, x.f_ext)?;
                // the model's dof is small (≤ a few dozen): a stack buffer, no allocation
                let mut buf = [Force::zero(); 64];
                let chunk = &mut buf[..n.min(64)];
                if n > 64 {
                    return Err(limbkin_core::Error::InvalidModel(
                        limbkin_core::ModelError::new(
                            limbkin_core::Subject::Chain,
                            limbkin_core::Problem::Other(
                                "joint_reaction_wrenches supports up to 64 joints",
                            ),
                        ),
                    ));
                }
                joint_reaction_wrenches(m, ws, r, chunk)?;
                for (k, f) in chunk.iter().enumerate() {
                    row[6 * k..6 * k + 6].copy_from_slice(f.to_vector().as_slice());
                }
                Ok(())
            },
        )
    }

    /// passive_torques(q, qd, out=None) -> (dof,) or (B, dof)
    ///
    /// −b q̇ − f_c sign(q̇) − k (q − q_rest): the joints' damping, Coulomb friction and springs.
    #[pyo3(signature = (q, qd, out=None))]
    fn passive_torques<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.per_row(
            py,
            q,
            &[(qd, "qd")],
            None,
            &[self.model.dof()],
            out,
            |m, _, x, row| passive_torques(m, x.q, x.a, row),
        )
    }

    /// Viscous damping per joint, shape (dof,).
    #[getter]
    fn damping<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        numpy::PyArray1::from_iter(py, self.model.joints().iter().map(|j| j.damping))
    }

    /// Coulomb friction per joint, shape (dof,).
    #[getter]
    fn friction<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        numpy::PyArray1::from_iter(py, self.model.joints().iter().map(|j| j.friction))
    }

    /// Armature (rotor inertia) per joint, shape (dof,).
    #[getter]
    fn armature<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        numpy::PyArray1::from_iter(py, self.model.joints().iter().map(|j| j.armature))
    }

    /// Total mass carried by the movable joints (kg).
    #[getter]
    fn total_mass(&self) -> f64 {
        self.model.total_mass()
    }

    /// set_joint_dynamics(joint, damping=None, friction=None, armature=None, stiffness=None, rest_position=None)
    ///
    /// Sets the passive properties of one joint (by name).
    #[pyo3(signature = (joint, damping=None, friction=None, armature=None, stiffness=None, rest_position=None))]
    fn set_joint_dynamics(
        &mut self,
        joint: &str,
        damping: Option<f64>,
        friction: Option<f64>,
        armature: Option<f64>,
        stiffness: Option<f64>,
        rest_position: Option<f64>,
    ) -> PyResult<()> {
        let k = self
            .model
            .joint_index(joint)
            .map_err(|e| pyo3::exceptions::PyKeyError::new_err(e.to_string()))?;
        let mut props = self.model.joint_dynamics(k);
        for (slot, v) in [
            (&mut props.damping, damping),
            (&mut props.friction, friction),
            (&mut props.armature, armature),
            (&mut props.stiffness, stiffness),
            (&mut props.rest_position, rest_position),
        ] {
            if let Some(v) = v {
                *slot = v;
            }
        }
        self.model.set_joint_dynamics(k, props).py()
    }
}
