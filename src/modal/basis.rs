//! The prestressed system and its modal basis (MODEL.md §7, the paper's Eq. 17).
//!
//! `K1 = K_a + K_GF + K_GT + K_b` with the axial forces and torques of the static
//! solution and the contact stiffness of the nodes in contact; `M = M_a + M_fi + M_fe`.
//! All matrices use the full linear frame coupling (torsion and bending of a curved
//! string couple in the dynamics). The basis is the lowest modes of `sym(K1) phi = w² M phi`.

use crate::linalg::band::BandMatrix;
use crate::linalg::eigen::{self, Deflation, ModalError};
use crate::modal::kind::{EnergySplit, ModeKind};
use crate::modal::system::SystemMatrices;
use crate::statics::rigid;
use crate::Model;

/// A rigid-body mode that nothing couples to the rest of the system: frequency 0 at
/// every speed, kept out of the Campbell diagram.
#[derive(Debug, Clone)]
pub struct RigidMode {
    /// M-normalized, on the free dofs.
    pub vector: Vec<f64>,
    pub kind: ModeKind,
}

/// The pseudo-modal basis.
#[derive(Debug, Clone)]
pub struct ModalBasis {
    /// Rigid-body modes decoupled from everything else (not coordinates of the reduced
    /// system).
    pub rigid_modes: Vec<RigidMode>,
    /// Whether each basis mode is a rigid-body mode (eigenvalue 0) that the gyroscopic,
    /// fluid or damping terms couple to the others: it stays a coordinate.
    pub rigid: Vec<bool>,
    /// `w_m²` of `sym(K1) phi = w² M phi`, ascending.
    pub eigenvalues: Vec<f64>,
    /// `phi_m` on the free dofs, M-orthonormal.
    pub vectors: Vec<Vec<f64>>,
    /// Modes asked for by the case.
    pub requested: usize,
    /// The lowest modes that hold `[campbell] kinds` (at least `requested`; `requested`
    /// without kinds); the basis keeps these, plus the twin of a double eigenvalue.
    pub for_kinds: usize,
    /// Kind of each basis mode at rest.
    pub kinds: Vec<ModeKind>,
    /// Reduced energy matrices for the kinds.
    pub energy: EnergySplit,
    /// Sturm check: (shift, eigenvalues below it).
    pub sturm: (f64, usize),
    pub solver_cycles: usize,
    pub max_residual: f64,
}

impl ModalBasis {
    pub fn new(model: &Model, system: &SystemMatrices) -> Result<ModalBasis, ModalError> {
        let requested = model.case.campbell.modes;
        let k_sym = system.stiffness.symmetric_part();
        let free_motions = match &system.holding {
            Some(h) => rigid::free_motions(&model.mesh, &model.dofs, h, &system.mass),
            None => Vec::new(),
        };
        let deflation = Deflation {
            mass_images: free_motions
                .iter()
                .map(|r| system.mass.mul_vec(r))
                .collect(),
            grounds: rigid::pin_dofs(&free_motions)
                .into_iter()
                .map(|i| (i, k_sym.get(i, i).abs().max(1.0)))
                .collect(),
            modes: free_motions,
        };
        // The solver returns at least two more than asked (loosely converged), up to the
        // first one above its Sturm shift: enough to see whether the last asked mode has
        // a twin. More modes than the free dofs (less the
        // rigid modes) is an error there, never a silent cut.
        let (pairs, prefix) = lowest_with_kinds(model, &k_sym, system, requested, &deflation)?;
        // Keep the requested modes (or the lowest that hold the kinds asked), plus the
        // twin of a double eigenvalue cut in half.
        let mut keep = prefix.min(pairs.values.len());
        while keep < pairs.values.len() {
            // A pair the basis must not split: the reduced model needs both copies of a
            // whirling pair (the Sturm check's shift lies after the whole cluster).
            if eigen::same_eigenvalue(pairs.values[keep - 1], pairs.values[keep]) {
                keep += 1;
            } else {
                break;
            }
        }
        // Rigid-body modes first (eigenvalue 0), then the elastic ones.
        let elastic = &pairs.vectors[..keep];
        let terms = if deflation.modes.is_empty() {
            Vec::new()
        } else {
            coupling_terms(model, system, elastic)
        };
        let (coupled, decoupled): (Vec<Vec<f64>>, Vec<Vec<f64>>) = deflation
            .modes
            .iter()
            .cloned()
            .partition(|r| is_coupled(&terms, r, &deflation.modes, elastic));
        let rigid_count = coupled.len();
        let mut vectors = coupled;
        vectors.extend(pairs.vectors[..keep].iter().cloned());
        let mut eigenvalues = vec![0.0; rigid_count];
        eigenvalues.extend_from_slice(&pairs.values[..keep]);
        let size = vectors.len();
        let energy = EnergySplit::new(model, &vectors);
        let kinds = (0..size)
            .map(|m| {
                if m < rigid_count {
                    energy.classify_rigid_mode(m)
                } else {
                    energy.classify_basis_mode(m, size)
                }
            })
            .collect();
        let rigid_modes = if decoupled.is_empty() {
            Vec::new()
        } else {
            let split = EnergySplit::new(model, &decoupled);
            decoupled
                .iter()
                .enumerate()
                .map(|(m, v)| RigidMode {
                    vector: v.clone(),
                    kind: split.classify_rigid_mode(m),
                })
                .collect()
        };
        let mut rigid = vec![true; rigid_count];
        rigid.resize(size, false);
        Ok(ModalBasis {
            rigid_modes,
            rigid,
            eigenvalues,
            vectors,
            requested,
            for_kinds: prefix,
            kinds,
            energy,
            sturm: pairs.sturm,
            solver_cycles: pairs.cycles,
            max_residual: pairs.max_residual,
        })
    }

    /// The kinds of all rigid-body modes: the decoupled ones, then those that stay
    /// coordinates of the reduced system.
    pub fn rigid_kinds(&self) -> Vec<crate::model::dofs::Kind> {
        self.rigid_modes
            .iter()
            .map(|r| r.kind.kind)
            .chain(
                self.kinds
                    .iter()
                    .zip(&self.rigid)
                    .filter(|(_, &r)| r)
                    .map(|(k, _)| k.kind),
            )
            .collect()
    }

    /// Basis modes that are not rigid-body modes.
    pub fn elastic_count(&self) -> usize {
        self.rigid.iter().filter(|&&r| !r).count()
    }

    /// Coordinates of the reduced system (the rigid modes decoupled from it excluded).
    pub fn len(&self) -> usize {
        self.vectors.len()
    }

    pub fn is_empty(&self) -> bool {
        self.vectors.is_empty()
    }

    /// Natural frequencies at rest (Hz); a negative eigenvalue gives a negative value.
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.eigenvalues
            .iter()
            .map(|&l| l.signum() * l.abs().sqrt() / (2.0 * std::f64::consts::PI))
            .collect()
    }
}

/// The lowest eigenpairs, and how many of them the basis keeps: `requested`, or, when
/// `[campbell] kinds` asks for modes of each kind, the smallest number of lowest modes
/// that holds them (at least `requested`). The count asked of the solver doubles until
/// the kinds are there, up to the 2000 modes of the reduction or the free dofs; each
/// solve is the solver's usual one, checked by its Sturm count, so no mode below the
/// highest kept is missed.
fn lowest_with_kinds(
    model: &Model,
    k_sym: &BandMatrix,
    system: &SystemMatrices,
    requested: usize,
    deflation: &Deflation,
) -> Result<(eigen::Eigenpairs, usize), ModalError> {
    use crate::model::dofs::Kind;
    let wanted = model.case.campbell.kinds;
    let limit = 2000
        .min(k_sym.size().saturating_sub(deflation.modes.len()))
        .max(requested);
    let mut asked = requested;
    loop {
        let pairs = eigen::lowest_eigenpairs_deflated(k_sym, &system.mass, asked, deflation)?;
        if wanted.iter().all(|&n| n == 0) {
            return Ok((pairs, requested));
        }
        let n = asked.min(pairs.values.len());
        let split = EnergySplit::new(model, &pairs.vectors[..n]);
        let mut found = [0usize; 3];
        for m in 0..n {
            let slot = match split.classify_basis_mode(m, n).kind {
                Kind::Flexural => 0,
                Kind::Torsional => 1,
                Kind::Longitudinal => 2,
            };
            found[slot] += 1;
            if found.iter().zip(&wanted).all(|(f, w)| f >= w) {
                return Ok((pairs, (m + 1).max(requested)));
            }
        }
        if asked >= limit {
            let k = (0..3).find(|&k| found[k] < wanted[k]).unwrap_or(0);
            return Err(ModalError::KindsNotFound {
                kind: ["F", "T", "L"][k],
                wanted: wanted[k],
                found: found[k],
                modes: n,
            });
        }
        asked = (2 * asked).min(limit);
    }
}

/// Relative size under which a coupling term of a rigid-body mode is rounding.
const COUPLING_TOLERANCE: f64 = 1e-9;

/// A term of the reduced system that may couple a rigid-body mode: its band matrix,
/// whether an entry on the mode itself couples it (stiffness gives it a frequency; damping
/// alone leaves it a zero-frequency mode), and the size under which a reduced entry is
/// rounding: 1e-9 of the largest entry of the same reduced matrix among the elastic
/// modes (the rigid modes' components on the dofs a term acts on can be pure rounding).
struct CouplingTerm<'a> {
    matrix: &'a BandMatrix,
    own_entry_couples: bool,
    limit: f64,
}

/// The terms of the reduced system, with their rounding limits (computed once for all
/// the rigid modes).
fn coupling_terms<'a>(
    model: &Model,
    system: &'a SystemMatrices,
    elastic: &[Vec<f64>],
) -> Vec<CouplingTerm<'a>> {
    use crate::linalg::band::dot;
    let damping = &model.case.damping;
    let mut terms: Vec<(&BandMatrix, bool)> = vec![
        (&system.gyroscopic, false),
        (&system.fluid_damping, false),
        (&system.support_damping, false),
        (&system.fluid_stiffness, true),
        (&system.stiffness, true),
    ];
    if damping.mass != 0.0 {
        terms.push((&system.structural_mass, false));
    }
    if damping.stiffness != 0.0 {
        terms.push((&system.structural_stiffness, false));
    }
    terms
        .into_iter()
        .map(|(matrix, own_entry_couples)| {
            let images: Vec<Vec<f64>> = elastic.iter().map(|p| matrix.mul_vec(p)).collect();
            let scale = elastic
                .iter()
                .flat_map(|p| images.iter().map(move |xp| dot(p, xp).abs()))
                .fold(0.0, f64::max);
            CouplingTerm {
                matrix,
                own_entry_couples,
                limit: COUPLING_TOLERANCE * scale,
            }
        })
        .collect()
}

/// Whether any term couples rigid mode `r` to another mode of the basis (or gives it
/// stiffness): then it must stay a coordinate of the reduced system.
fn is_coupled(terms: &[CouplingTerm], r: &[f64], rigid: &[Vec<f64>], elastic: &[Vec<f64>]) -> bool {
    use crate::linalg::band::dot;
    terms.iter().any(|term| {
        let (xr, xtr) = (term.matrix.mul_vec(r), term.matrix.mul_transpose_vec(r));
        let limit = term.limit;
        (term.own_entry_couples && dot(r, &xr).abs() > limit)
            || rigid
                .iter()
                .chain(elastic)
                .filter(|p| p.as_slice() != r)
                .any(|p| dot(p, &xr).abs() > limit || dot(p, &xtr).abs() > limit)
    })
}
