//! The patch model and its step.

use crate::contact::{
    segment_stiffness_n_m, ContactNode, FootprintPoint, LayerTieSet, LayerTies, PlateFacetContact,
};
use crate::geometry::{FacetId, FacetSet, LayerNodes, SetMesh, SurfaceShape};
use crate::material::{CrushableFoam, Material};
use crate::mesh::{Constraint, NodeSet};
use crate::solver::{EnergyAccount, HexBlock, Kinematics, SolverError, SolverParams, StepClock};
use crate::spall::{SpallRecord, SpallSchedule};

use crate::plate::{CrushingPlate, MindlinPlate, Plate, RigidPlate};
use crate::report::PressureMap;

use super::{PatchConfig, PlateConfig};

/// What one patch step did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PatchStep {
    /// Time after the step, s.
    pub time_s: f64,
    pub dt_s: f64,
    /// Force of the ice on the plate, N (>= 0).
    pub force_n: f64,
    /// Contact centroid in the patch plane, m (zero without contact).
    pub centroid_m: [f64; 2],
}

/// Quantities sampled for the time series.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PatchSample {
    pub time_s: f64,
    pub force_n: f64,
    /// Plan area where hard ice (M1) touches the plate, m2.
    pub hard_area_m2: f64,
    /// Plan area where only crushed ice (M2) touches the plate, m2.
    pub soft_area_m2: f64,
    /// Force carried on the hard and on the soft area, N.
    pub hard_force_n: f64,
    pub soft_force_n: f64,
    /// Displacement of the plate centre along z since the start, m (negative: towards the ice).
    pub plate_centre_m: f64,
    /// Peak contact pressure on a plan position, Pa.
    pub max_pressure_pa: f64,
    pub energy: EnergyAccount,
    pub balance_error: f64,
}

/// The IceCrush process-surface patch.
#[derive(Debug)]
pub struct Patch {
    /// Facet nodes: the M1 set's nodes first, then the M2 set's (same positions).
    pub nodes: NodeSet,
    /// `blocks[0]` is the M1 set, `blocks[1]` the M2 set; element `e` of both is the same hex.
    pub blocks: [HexBlock; 2],
    pub plate: Plate,
    /// Energy of the plate at the start (kinetic), J.
    plate_e0_j: f64,
    /// The plate's internal forces of the coming step (formed beside the contact pass).
    plate_f_int: Vec<f64>,
    mesh: SetMesh,
    /// Block element `j` is mesh hexahedron `hex_of_elem[j]` (the blocks hold the elements
    /// stack by stack, see [`HexBlock::pair_stacks`]); `elem_of_hex` is the inverse.
    hex_of_elem: Vec<u32>,
    elem_of_hex: Vec<u32>,
    set_nodes: usize,
    /// Plan position of each set node, its coordinates and tributary plan area (m2).
    plan_of: Vec<u32>,
    plan_area: Vec<f64>,
    plan_xy: Vec<[f64; 2]>,
    contact: PlateFacetContact,
    /// Penalty ties between the layers and to the base (empty with shared layer nodes):
    /// M1's then M2's.
    ties: LayerTieSet,
    /// Tie of each node as the upper end (`u32::MAX`: none).
    tie_of_upper: Vec<u32>,
    /// What lies under each hexahedron's bottom face with penalty ties: [`UNDER_NONE`]
    /// (not a layer's bottom element), [`UNDER_BASE`] or the hexahedron below.
    under_hex: Vec<u32>,
    schedule: SpallSchedule,
    records: Vec<SpallRecord>,
    /// Dead facets: `dead[set][(layer - 1) * sectors + sector]`.
    dead: [Vec<bool>; 2],
    /// The process surface's shape (sectors, rim).
    shape: std::sync::Arc<dyn SurfaceShape>,
    /// Contact entries (indices into `contact`) of nodes on the rim of the plan.
    rim_contacts: Vec<u32>,
    /// Whether each plan position lies on the rim ([`SurfaceShape::on_rim`]).
    plan_rim: Vec<bool>,
    /// Sector shares of contact entry `i`: `node_sector_share[start[i]..start[i + 1]]`,
    /// `(sector, fraction of the node's force)`.
    node_sector_start: Vec<u32>,
    node_sector_share: Vec<(u16, f64)>,
    /// Time the contact first carried force on the rim, s.
    rim_contact_s: Option<f64>,
    params: SolverParams,
    contact_penalty: f64,
    pub energy: EnergyAccount,
    clock: StepClock,
    plate_dt_s: f64,
    contact_dt_s: f64,
    last_force_n: f64,
    /// Moments `[sum F y, sum F x]` of the last contact pass, N m.
    last_moment_nm: [f64; 2],
    apex_z: f64,
    // Scratch for sampling (no allocation per sample).
    plan_flag: Vec<u8>,
    plan_force: Vec<f64>,
}

/// [`Patch::under_hex`]: the hexahedron is not the bottom element of a layer.
const UNDER_NONE: u32 = u32::MAX;
/// [`Patch::under_hex`]: the hexahedron sits on the rigid base.
const UNDER_BASE: u32 = u32::MAX - 1;

#[allow(clippy::too_many_arguments)]
fn foam_block(
    name: &str,
    foam: &CrushableFoam,
    density: f64,
    mesh: &SetMesh,
    order: &[u32],
    offset: u32,
    nodes: &NodeSet,
    kinematics: Kinematics,
) -> Result<HexBlock, SolverError> {
    let mut m = foam.clone();
    m.density_kg_m3 = density;
    let conn: Vec<[u32; 8]> = order
        .iter()
        .map(|&e| {
            let mut c = mesh.hexes[e as usize];
            for n in c.iter_mut() {
                *n += offset;
            }
            c
        })
        .collect();
    HexBlock::new(name, Material::Foam(m), conn, kinematics, nodes)
}

/// With separate layer nodes, what lies under each hexahedron's bottom face (see
/// [`Patch::under_hex`]): the hexahedron whose top face holds the tie partners of its
/// bottom nodes, or the base.
fn under_hexes(mesh: &SetMesh) -> Vec<u32> {
    let mut under = vec![UNDER_NONE; mesh.hexes.len()];
    if mesh.layer_nodes == LayerNodes::Shared {
        return under;
    }
    let n = mesh.node_count();
    let mut lower_of = vec![u32::MAX; n];
    for &[lo, up] in &mesh.interfaces {
        lower_of[up as usize] = lo;
    }
    let mut on_base = vec![false; n];
    for &b in &mesh.base_nodes {
        on_base[b as usize] = true;
    }
    let mut by_top = std::collections::HashMap::new();
    for (e, h) in mesh.hexes.iter().enumerate() {
        by_top.insert([h[4], h[5], h[6], h[7]], e as u32);
    }
    for (e, h) in mesh.hexes.iter().enumerate() {
        if h[..4].iter().all(|&k| on_base[k as usize]) {
            under[e] = UNDER_BASE;
        } else if h[..4].iter().all(|&k| lower_of[k as usize] != u32::MAX) {
            let face = [h[0], h[1], h[2], h[3]].map(|k| lower_of[k as usize]);
            if let Some(&below) = by_top.get(&face) {
                under[e] = below;
            }
        }
    }
    under
}

/// The mesh hexahedra stack by stack: element `stack * cells + level` of the result is the
/// hexahedron over the stack's plan quadrilateral whose bottom nodes are at `level`
/// (stacks numbered in the order their quadrilaterals first appear in the mesh). The
/// identity if the mesh is not such a stacked column mesh.
fn stack_order(mesh: &SetMesh) -> Vec<u32> {
    let levels = mesh.levels;
    let n = mesh.hexes.len();
    let identity = || (0..n as u32).collect();
    if levels < 2 || !n.is_multiple_of(levels - 1) {
        return identity();
    }
    let cells = levels - 1;
    let mut stack_of = std::collections::HashMap::new();
    let mut order = vec![u32::MAX; n];
    for (e, h) in mesh.hexes.iter().enumerate() {
        let cols = [h[0], h[1], h[2], h[3]].map(|k| k as usize / levels);
        let level = h[0] as usize % levels;
        let next = stack_of.len();
        let stack = *stack_of.entry(cols).or_insert(next);
        let j = stack * cells + level;
        if level >= cells || j >= n || order[j] != u32::MAX {
            return identity();
        }
        order[j] = e as u32;
    }
    order
}

impl Patch {
    /// Builds the patch: meshes the process surface, makes the M1 and M2 sets, fixes the base,
    /// places the plate touching the apex (plus `initial_gap_m`) and applies the spalls due at
    /// time 0.
    pub fn new(config: &PatchConfig) -> Result<Self, SolverError> {
        let penalty = config.layer_ties == LayerTies::Penalty;
        let layer_nodes = if penalty {
            LayerNodes::Separate
        } else {
            LayerNodes::Shared
        };
        let kinematics = if config.in_plane_stress {
            Kinematics::General
        } else {
            Kinematics::Column
        };
        let mesh = config
            .geometry
            .set_mesh_with(layer_nodes)
            .map_err(|e| SolverError::Setup(format!("process surface: {e}")))?;
        let n = mesh.x.len();
        let mut x = mesh.x.clone();
        x.extend_from_slice(&mesh.x);
        let mut y = mesh.y.clone();
        y.extend_from_slice(&mesh.y);
        let mut z = mesh.z.clone();
        z.extend_from_slice(&mesh.z);
        let mut nodes = NodeSet::new(x, y, z);
        nodes.set_constraints(0..2 * n, Constraint::AlongZ);
        let base: Vec<usize> = mesh
            .base_nodes
            .iter()
            .flat_map(|&b| [b as usize, b as usize + n])
            .collect();
        // Shared nodes: the last layer's bottom nodes are the base. Penalty ties: they are
        // tied to it, like every interface node to its partner (M1's ties, then M2's).
        let (ties, tie_of_upper) = if penalty {
            let offset = |set: u32| move |p: &[u32; 2]| p.map(|k| k + set * n as u32);
            let pairs: Vec<[u32; 2]> = (0..2)
                .flat_map(|set| mesh.interfaces.iter().map(offset(set)))
                .collect();
            let base_u32: Vec<u32> = base.iter().map(|&b| b as u32).collect();
            let ties = LayerTieSet::new(&pairs, &base_u32, &nodes);
            let mut of_upper = vec![u32::MAX; 2 * n];
            for i in 0..ties.len() {
                of_upper[ties.upper(i)] = i as u32;
            }
            (ties, of_upper)
        } else {
            nodes.set_constraints(base, Constraint::Fixed);
            (LayerTieSet::default(), Vec::new())
        };
        let under_hex = under_hexes(&mesh);
        let split = if config.split_mass { 0.5 } else { 1.0 };
        let hex_of_elem = stack_order(&mesh);
        let mut elem_of_hex = vec![0u32; hex_of_elem.len()];
        for (j, &e) in hex_of_elem.iter().enumerate() {
            elem_of_hex[e as usize] = j as u32;
        }
        let b1 = foam_block(
            "M1",
            &config.m1,
            split * config.m1.density_kg_m3,
            &mesh,
            &hex_of_elem,
            0,
            &nodes,
            kinematics,
        )?;
        let b2 = foam_block(
            "M2",
            &config.m2,
            split * config.m2.density_kg_m3,
            &mesh,
            &hex_of_elem,
            n as u32,
            &nodes,
            kinematics,
        )?;
        let mut blocks = [b1, b2];
        HexBlock::pair_stacks(&mut blocks, mesh.levels, n);

        // Plan positions: node columns share x, y.
        let mut plan_of = vec![0u32; n];
        let mut plan_xy: Vec<[f64; 2]> = Vec::new();
        {
            let scale = 1e9 / config.geometry.base_m().max(1e-9);
            let mut map = std::collections::HashMap::new();
            for i in 0..n {
                let key = (
                    (mesh.x[i] * scale).round() as i64,
                    (mesh.y[i] * scale).round() as i64,
                );
                let id = *map.entry(key).or_insert_with(|| {
                    plan_xy.push([mesh.x[i], mesh.y[i]]);
                    plan_xy.len() - 1
                });
                plan_of[i] = id as u32;
            }
        }
        let mut plan_area = vec![0.0; plan_xy.len()];
        {
            // The bottom element row (bottom nodes on the base) covers the plan exactly once.
            let mut on_base = vec![false; n];
            for &b in &mesh.base_nodes {
                on_base[b as usize] = true;
            }
            for (e, h) in mesh.hexes.iter().enumerate() {
                if h[..4].iter().all(|&k| on_base[k as usize]) {
                    for &k in &h[..4] {
                        plan_area[plan_of[k as usize] as usize] += 0.25 * mesh.footprint_area[e];
                    }
                }
            }
        }
        let plan_rim: Vec<bool> = plan_xy
            .iter()
            .map(|&[x, y]| config.geometry.shape.on_rim(x, y))
            .collect();
        let apex_z = mesh.z.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let plate_z0 = apex_z + config.initial_gap_m;
        let plate = build_plate(&config.plate, config.geometry.base_m(), plate_z0)?;
        let plate_dt_s = plate.stable_time_step();
        let facets = mesh.layers * mesh.sectors();
        let mut schedule = SpallSchedule::new(config.spalls.clone());
        schedule.set_law_arm_depth_m(law_arm_depth_m(&mesh.z, &plan_of, plan_xy.len(), apex_z));
        let plan_count = plan_xy.len();
        let mut patch = Patch {
            nodes,
            blocks,
            plate,
            plate_e0_j: 0.0,
            plate_f_int: Vec::new(),
            set_nodes: n,
            plan_of,
            plan_area,
            plan_xy,
            contact: PlateFacetContact::default(),
            ties,
            tie_of_upper,
            under_hex,
            schedule,
            records: Vec::new(),
            dead: [vec![false; facets], vec![false; facets]],
            shape: config.geometry.shape.clone(),
            rim_contacts: Vec::new(),
            rim_contact_s: None,
            plan_rim,
            node_sector_start: vec![0],
            node_sector_share: Vec::new(),
            params: config.solver,
            contact_penalty: config.contact_penalty,
            energy: EnergyAccount::default(),
            clock: StepClock::start(f64::INFINITY, &config.solver),
            plate_dt_s,
            contact_dt_s: f64::INFINITY,
            last_force_n: 0.0,
            last_moment_nm: [0.0; 2],
            apex_z,
            plan_flag: vec![0; plan_count],
            plan_force: vec![0.0; plan_count],
            mesh,
            hex_of_elem,
            elem_of_hex,
        };
        patch.apply_due_spalls(0.0)?;
        patch.rebuild();
        // A zero-length force pass gives the first stable step.
        patch.nodes.clear_forces();
        let stable = HexBlock::compute_pair_forces(
            &mut patch.blocks,
            &mut patch.nodes,
            0.0,
            &patch.params.element,
            0.0,
            0,
        )?
        .stable_dt_s;
        let stable = stable.min(patch.plate_dt_s).min(patch.contact_dt_s);
        patch.clock = StepClock::start(stable, &patch.params);
        patch.energy.kinetic_j = patch.nodes.kinetic_energy();
        patch.energy.initial_j = patch.energy.kinetic_j;
        Ok(patch)
    }

    /// Number of hexahedra (both sets).
    pub fn hexahedra(&self) -> usize {
        self.blocks[0].len() + self.blocks[1].len()
    }

    pub fn shells(&self) -> usize {
        match &self.plate {
            Plate::Elastic(p) => p.element_count(),
            Plate::Rigid(_) => 0,
        }
    }

    pub fn node_count(&self) -> usize {
        self.nodes.len()
            + match &self.plate {
                Plate::Elastic(p) => p.node_count(),
                Plate::Rigid(_) => 0,
            }
    }

    /// Sets the plate moving at `vz_m_s` as a whole before the first step (an impact starts
    /// with the hull already moving; an indentation test with the plate at its rate), so no
    /// start-up jolt rings through the plate. Its kinetic energy joins the initial energy.
    pub fn start_plate(&mut self, vz_m_s: f64) -> Result<(), SolverError> {
        if self.clock.steps > 0 {
            return Err(SolverError::Setup(
                "the plate can only be started before the first step".into(),
            ));
        }
        match &mut self.plate {
            Plate::Elastic(p) => p.set_uniform_velocity(vz_m_s),
            Plate::Rigid(p) => p.set_uniform_velocity(vz_m_s),
        }
        .map_err(|e| SolverError::Setup(format!("plate: {e}")))?;
        self.plate.set_prescribed_velocity_all(vz_m_s);
        self.plate_e0_j = self.plate.kinetic_energy();
        self.energy.initial_j = self.energy.kinetic_j + self.plate_e0_j;
        self.energy.plate_j = self.plate_e0_j;
        Ok(())
    }

    /// Time, s.
    pub fn time_s(&self) -> f64 {
        self.clock.time_s
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.clock.steps
    }

    /// The step the next call will take, s.
    pub fn next_dt(&self) -> f64 {
        self.clock.dt_next_s
    }

    pub fn stable_dt(&self) -> f64 {
        self.clock.stable_dt_s
    }

    /// Height of the apex above the patch origin, m.
    pub fn apex_z(&self) -> f64 {
        self.apex_z
    }

    pub fn spall_records(&self) -> &[SpallRecord] {
        &self.records
    }

    pub fn schedule(&self) -> &SpallSchedule {
        &self.schedule
    }

    /// Force of the ice on the plate in the last step, N.
    pub fn force_n(&self) -> f64 {
        self.last_force_n
    }

    pub fn set_mesh(&self) -> &SetMesh {
        &self.mesh
    }

    /// The penalty ties between the layers and to the base (empty with shared layer
    /// nodes): M1's interface ties, M2's, then the base ties (M1's and M2's of each plan
    /// node in turn).
    pub fn layer_ties(&self) -> &LayerTieSet {
        &self.ties
    }

    /// Index of facet `f` in `dead`; `None` if the surface has no such facet.
    fn facet_index(&self, f: &FacetId) -> Option<usize> {
        let sectors = self.mesh.sectors();
        ((1..=self.mesh.layers).contains(&f.layer) && f.sector < sectors)
            .then(|| (f.layer - 1) * sectors + f.sector)
    }

    /// Is facet `f` dead? (`false` for a facet the surface does not have.)
    pub fn is_dead(&self, f: &FacetId) -> bool {
        self.facet_index(f)
            .is_some_and(|k| self.dead[f.set.index()][k])
    }

    /// The process surface's shape.
    pub fn shape(&self) -> &dyn SurfaceShape {
        &*self.shape
    }

    /// Time at which contact first carried force on the rim of the plan (where load
    /// beyond the patch is missing), s; `None` if it has not.
    pub fn rim_contact_s(&self) -> Option<f64> {
        self.rim_contact_s
    }

    /// Contact force of the last step on each sector, N, written into `out` (one entry
    /// per sector; resized). A node's force is shared among the sectors of the alive
    /// elements whose tops it carries, by their tributary areas, so the entries sum to the
    /// total force.
    pub fn sector_forces_into(&self, out: &mut Vec<f64>) {
        self.sector_forces_of_into(None, out);
    }

    /// As [`Patch::sector_forces_into`], the force on the nodes of one facet set only
    /// (`Some(FacetSet::M1)`: the hard ice's share), or of both (`None`), N.
    pub fn sector_forces_of_into(&self, set: Option<FacetSet>, out: &mut Vec<f64>) {
        let sectors = self.mesh.sectors();
        out.clear();
        out.resize(sectors, 0.0);
        for i in 0..self.contact.len() {
            let f = self.contact.force(i);
            let node_set = if self.contact.node(i) < self.set_nodes {
                FacetSet::M1
            } else {
                FacetSet::M2
            };
            if f <= 0.0 || set.is_some_and(|s| s != node_set) {
                continue;
            }
            let (a, b) = (self.node_sector_start[i], self.node_sector_start[i + 1]);
            for &(s, w) in &self.node_sector_share[a as usize..b as usize] {
                out[s as usize] += w * f;
            }
        }
    }

    /// Contact-limited step `sqrt(m / k)` over the contact nodes, s.
    fn contact_dt(&self) -> f64 {
        let mut dt = f64::INFINITY;
        for i in 0..self.contact.len() {
            let n = self.contact.node(i);
            let m = self.nodes.mass[n];
            let k = self.contact.stiffness(i);
            if m > 0.0 && k > 0.0 {
                dt = dt.min((m / k).sqrt());
            }
        }
        dt
    }
}

impl Patch {
    /// Recomputes what depends on which elements are alive: lumped masses, the exposed top
    /// nodes that can touch the plate and their penalty stiffness. Kinetic energy lost by
    /// nodes that lose mass (spalled material) and the energy of the penalty springs that
    /// die with the spalled facets are booked as `removed_j`.
    fn rebuild(&mut self) {
        let ke_before = self.nodes.kinetic_energy();
        let contact_before = self.contact.energy(&self.nodes, &self.plate);
        let ties_before = self.ties.energy(&self.nodes);
        self.nodes.mass.fill(0.0);
        for b in &self.blocks {
            b.add_lumped_mass(&mut self.nodes.mass);
        }
        for i in 0..self.nodes.len() {
            if self.nodes.mass[i] == 0.0 {
                self.nodes.vz[i] = 0.0;
            }
        }
        self.energy.removed_j += ke_before - self.nodes.kinetic_energy();

        let total = self.nodes.len();
        let mut top_area = vec![0.0; total];
        let mut top_h = vec![f64::INFINITY; total];
        let mut is_bottom = vec![false; total];
        // (node, sector, tributary area) of every alive element's top corners.
        let mut shares: Vec<(u32, u16, f64)> = Vec::new();
        for b in &self.blocks {
            for e in 0..b.len() {
                if !b.is_alive(e) {
                    continue;
                }
                let conn = &b.conn[e];
                let hex = self.hex_of_elem[e] as usize;
                let a = self.mesh.footprint_area[hex];
                let h = b.initial_volume(e) / a;
                for &k in &conn[4..8] {
                    top_area[k as usize] += 0.25 * a;
                    top_h[k as usize] = top_h[k as usize].min(h);
                    shares.push((k, self.mesh.hex_sector[hex], 0.25 * a));
                }
                for &k in &conn[..4] {
                    is_bottom[k as usize] = true;
                }
            }
        }
        // A tie's upper node covers its lower one: the top of a layer under an alive
        // element is no contact surface.
        for i in 0..self.ties.len() {
            if let Some(lo) = self.ties.lower(i) {
                if is_bottom[self.ties.upper(i)] {
                    is_bottom[lo] = true;
                }
            }
        }
        self.rebuild_ties();
        self.energy.removed_j += ties_before - self.ties.energy(&self.nodes);
        let modulus = |b: &HexBlock| match &b.material {
            Material::Foam(m) => m.youngs_modulus_pa.max(m.curve.max_slope()),
            Material::Elastic(m) => m.youngs_modulus_pa,
            Material::Rigid { .. } => 0.0,
        };
        let e_set = [modulus(&self.blocks[0]), modulus(&self.blocks[1])];
        let mut entries = Vec::new();
        for k in 0..total {
            if top_area[k] > 0.0 && !is_bottom[k] {
                let set = (k >= self.set_nodes) as usize;
                entries.push(ContactNode {
                    node: k as u32,
                    stiffness_n_m: self.contact_penalty * e_set[set] * top_area[k] / top_h[k],
                    point: self
                        .plate
                        .locate(self.nodes.x[k], self.nodes.y[k])
                        .expect("the plate covers the process surface (checked at build)"),
                });
            }
        }
        // Nodes already in contact keep their ignored penetration; fresh ones that start
        // past the plate's surface (exposed by a spall) start from there.
        let mut old_offset = vec![f64::NAN; total];
        for i in 0..self.contact.len() {
            old_offset[self.contact.node(i)] = self.contact.offset(i);
        }
        let mut contact = PlateFacetContact::new(&entries);
        contact.set_tilt(self.contact.tilt());
        for i in 0..contact.len() {
            let n = contact.node(i);
            let off = if old_offset[n].is_nan() {
                contact.penetration(i, &self.nodes, &self.plate)
            } else {
                old_offset[n]
            };
            contact.set_offset(i, off);
        }
        self.energy.removed_j += contact_before - contact.energy(&self.nodes, &self.plate);
        // Each contact node's share of each sector, and the contact nodes on the rim.
        shares.sort_by_key(|&(k, s, _)| (k, s));
        let mut entry_of = vec![u32::MAX; total];
        for i in 0..contact.len() {
            entry_of[contact.node(i)] = i as u32;
        }
        let mut per_entry: Vec<Vec<(u16, f64)>> = vec![Vec::new(); contact.len()];
        for &(k, sector, a) in &shares {
            let i = entry_of[k as usize];
            if i == u32::MAX {
                continue;
            }
            let list = &mut per_entry[i as usize];
            match list.last_mut() {
                Some(last) if last.0 == sector => last.1 += a,
                _ => list.push((sector, a)),
            }
        }
        self.node_sector_start.clear();
        self.node_sector_share.clear();
        for list in &per_entry {
            self.node_sector_start
                .push(self.node_sector_share.len() as u32);
            let sum: f64 = list.iter().map(|x| x.1).sum();
            for &(sector, a) in list {
                self.node_sector_share.push((sector, a / sum));
            }
        }
        self.node_sector_start
            .push(self.node_sector_share.len() as u32);
        self.rim_contacts.clear();
        for i in 0..contact.len() {
            let n = contact.node(i);
            let local = if n < self.set_nodes {
                n
            } else {
                n - self.set_nodes
            };
            if self.plan_rim[self.plan_of[local] as usize] {
                self.rim_contacts.push(i as u32);
            }
        }
        self.contact = contact;
        self.contact_dt_s = self.contact_dt().min(self.ties.stable_dt(&self.nodes.mass));
    }

    /// The stiffness of every penalty tie from the alive elements on both sides
    /// (`contact::layer_ties`): each layer-bottom element's segment stiffness
    /// `SLSFAC SFS K A^2 / V` (the smaller of its own and the element's below, against the
    /// base its own), a quarter on each of its bottom corners' ties.
    fn rebuild_ties(&mut self) {
        if self.ties.is_empty() {
            return;
        }
        let mut k = vec![0.0; self.ties.len()];
        for b in &self.blocks {
            // Bulk modulus E / (3 (1 - 2 nu)) with the foams' Poisson ratio 0.
            let bulk = match &b.material {
                Material::Foam(m) => m.youngs_modulus_pa / 3.0,
                Material::Elastic(m) => m.youngs_modulus_pa / (3.0 * (1.0 - 2.0 * m.poisson_ratio)),
                Material::Rigid { .. } => 0.0,
            };
            for e in 0..b.len() {
                let hex = self.hex_of_elem[e] as usize;
                let under = self.under_hex[hex];
                if under == UNDER_NONE || !b.is_alive(e) {
                    continue;
                }
                let a = self.mesh.footprint_area[hex];
                let mut seg = segment_stiffness_n_m(bulk, a, b.initial_volume(e));
                if under != UNDER_BASE {
                    let below = self.elem_of_hex[under as usize] as usize;
                    if !b.is_alive(below) {
                        continue;
                    }
                    seg = seg.min(segment_stiffness_n_m(bulk, a, b.initial_volume(below)));
                }
                for &node in &b.conn[e][..4] {
                    let tie = self.tie_of_upper[node as usize];
                    debug_assert!(tie != u32::MAX, "a layer's bottom node has a tie");
                    k[tie as usize] += 0.25 * seg;
                }
            }
        }
        for (i, &ki) in k.iter().enumerate() {
            self.ties.set_stiffness(i, ki);
        }
    }

    /// Fires the spall events due now (time; `penetration_m` for depth events; the last
    /// step's contact force, and the penetration, for load events): their facets die at once, with all their contacts and ties. Returns how many events fired.
    pub fn apply_due_spalls(&mut self, penetration_m: f64) -> Result<usize, SolverError> {
        if self
            .schedule
            .take_due(self.clock.time_s, penetration_m, self.last_force_n)
            .is_empty()
        {
            return Ok(0);
        }
        let due = self.schedule.last_due().to_vec();
        for &ev in &due {
            let mut event = self.schedule.events()[ev].clone();
            if event.is_from_contact() {
                event.kill = self.contact_kill();
                if event.kill.is_empty() {
                    // Nothing left to spall (every M1 facet and every M2 facet above the
                    // last layer gone): the event passes without a record.
                    continue;
                }
            }
            for f in &event.kill {
                let Some(k) = self.facet_index(f) else {
                    return Err(SolverError::Setup(format!(
                        "spall event {ev} names facet {f}, which the process surface does not have"
                    )));
                };
                let s = f.set.index();
                self.dead[s][k] = true;
                let hexes: Vec<usize> = self
                    .mesh
                    .facet_hexes(f.layer, f.sector)
                    .unwrap_or(&[])
                    .iter()
                    .map(|&e| self.elem_of_hex[e as usize] as usize)
                    .collect();
                self.blocks[s].kill_many(&hexes);
            }
            self.records.push(SpallRecord {
                event: ev,
                trigger: event.trigger,
                time_s: self.clock.time_s,
                penetration_m,
                force_before_n: self.last_force_n,
                facets: event.kill.clone(),
            });
        }
        self.rebuild();
        Ok(due.len())
    }

    /// The facets a "contact" event kills now ([`crate::spall::contact_kill`] on the last
    /// step's sector forces).
    fn contact_kill(&self) -> Vec<FacetId> {
        let (mut hard, mut total) = (Vec::new(), Vec::new());
        self.sector_forces_of_into(Some(FacetSet::M1), &mut hard);
        self.sector_forces_of_into(None, &mut total);
        crate::spall::contact_kill(&crate::spall::ContactState {
            layers: self.mesh.layers,
            sectors: self.mesh.sectors(),
            label: self.shape.sector_label(),
            dead_m1: &self.dead[0],
            dead_m2: &self.dead[1],
            hard_n: &hard,
            total_n: &total,
        })
    }

    /// One explicit step with the plate driven at `plate_velocity_m_s` along z (negative:
    /// towards the ice). Spalls are not applied here: call [`Patch::apply_due_spalls`] with
    /// the penetration after the step.
    pub fn step(&mut self, plate_velocity_m_s: f64) -> Result<PatchStep, SolverError> {
        let clock = self.clock;
        let dt = clock.dt_next_s;
        // Contact first: it reads the positions of the facet nodes and the plate at the start
        // of the step; beside it the plate forms its internal forces, which read the plate's
        // displacements only. Then the facets and the plate advance independently, side by
        // side (the plate with the contact's forces on it, entry by entry): the operations
        // of the plate's own step, in its order.
        let (nodes, contact, ties, plate, f_int) = (
            &mut self.nodes,
            &mut self.contact,
            &mut self.ties,
            &self.plate,
            &mut self.plate_f_int,
        );
        let ((c, ties_j), ()) = rayon::join(
            || {
                nodes.clear_forces();
                let c = contact.apply(nodes, plate);
                (c, ties.apply(nodes))
            },
            || plate.internal_forces_of_step(f_int),
        );
        if self.rim_contact_s.is_none()
            && self
                .rim_contacts
                .iter()
                .any(|&i| self.contact.force(i as usize) > 0.0)
        {
            self.rim_contact_s = Some(clock.time_s);
        }
        let (blocks, nodes, plate, contact, f_int) = (
            &mut self.blocks,
            &mut self.nodes,
            &mut self.plate,
            &self.contact,
            &mut self.plate_f_int,
        );
        let (dt_prev, params, time_s, steps) = (
            clock.dt_prev_s,
            &self.params.element,
            clock.time_s,
            clock.steps,
        );
        let (facets, plate_step) = rayon::join(
            || -> Result<_, SolverError> {
                HexBlock::step_pair(blocks, nodes, dt_prev, dt, params, time_s, steps)
            },
            || {
                plate.begin_step();
                contact.load_plate(plate);
                plate.set_prescribed_velocity_all(plate_velocity_m_s);
                plate.step_with_internal(dt, f_int)
            },
        );
        let (s, ns) = facets?;
        let ps = plate_step.map_err(|e| SolverError::Setup(format!("plate: {e}")))?;
        self.energy.internal_j += s.internal_j;
        self.energy.hourglass_j += s.hourglass_j;
        self.energy.damping_j += s.damping_j;
        self.energy.kinetic_j = ns.kinetic_j;
        // The plate's integrator conserves its energy exactly up to the work done on it.
        self.energy.plate_j =
            self.plate_e0_j + self.plate.prescribed_work() + self.plate.external_work();
        self.energy.contact_j = c.energy_j + ties_j;
        self.energy.external_work_j += ns.constraint_work_j + ps.prescribed_work_j;
        self.last_force_n = c.force_n;
        self.last_moment_nm = c.moment_nm;
        let stable = s.stable_dt_s.min(self.plate_dt_s).min(self.contact_dt_s);
        self.clock
            .close_step(dt, stable, &self.energy, &self.params)?;
        let centroid_m = if c.force_n > 0.0 {
            [c.moment_nm[1] / c.force_n, c.moment_nm[0] / c.force_n]
        } else {
            [0.0; 2]
        };
        Ok(PatchStep {
            time_s: self.clock.time_s,
            dt_s: dt,
            force_n: c.force_n,
            centroid_m,
        })
    }

    /// Tilts the plate: its surface becomes the plate's plus `gx x + gy y` in the patch frame
    /// (`slopes = [gx, gy]`, see [`PlateFacetContact::set_tilt`]). A change of tilt under load
    /// does work on the patch, `-sum F (dgx x + dgy y)` (the plate pushes the nodes along
    /// `-z`), booked as external work from the last contact pass's moments.
    pub fn set_plate_tilt(&mut self, slopes: [f64; 2]) {
        let [gx0, gy0] = self.contact.tilt();
        self.energy.external_work_j -=
            self.last_moment_nm[1] * (slopes[0] - gx0) + self.last_moment_nm[0] * (slopes[1] - gy0);
        self.contact.set_tilt(slopes);
    }

    /// The plate's slopes `[dz/dx, dz/dy]` in the patch frame (see [`Patch::set_plate_tilt`]).
    pub fn plate_tilt(&self) -> [f64; 2] {
        self.contact.tilt()
    }

    /// The plan positions in contact now, with their tributary areas and forces, into `out`
    /// (cleared first).
    pub fn contact_footprint_into(&mut self, out: &mut Vec<FootprintPoint>) {
        self.classify_plan();
        out.clear();
        for p in 0..self.plan_flag.len() {
            let f = self.plan_force[p];
            if self.plan_flag[p] != 0 && f > 0.0 {
                let [x, y] = self.plan_xy[p];
                out.push(FootprintPoint {
                    x_m: x,
                    y_m: y,
                    area_m2: self.plan_area[p],
                    force_n: f,
                });
            }
        }
    }

    /// Flags every plan position touched by M1 (bit 1) and M2 (bit 2), with its force.
    fn classify_plan(&mut self) {
        self.plan_flag.fill(0);
        self.plan_force.fill(0.0);
        for i in 0..self.contact.len() {
            let f = self.contact.force(i);
            if f <= 0.0 {
                continue;
            }
            let n = self.contact.node(i);
            let (local, bit) = if n < self.set_nodes {
                (n, 1)
            } else {
                (n - self.set_nodes, 2)
            };
            let p = self.plan_of[local] as usize;
            self.plan_flag[p] |= bit;
            self.plan_force[p] += f;
        }
    }

    /// Contact areas, forces, plate displacement and energies now.
    pub fn sample(&mut self) -> PatchSample {
        self.classify_plan();
        let mut s = PatchSample {
            time_s: self.clock.time_s,
            force_n: self.last_force_n,
            plate_centre_m: self.plate.centre_displacement(),
            energy: self.energy,
            balance_error: self.energy.balance_error(),
            ..Default::default()
        };
        for p in 0..self.plan_flag.len() {
            let flag = self.plan_flag[p];
            if flag == 0 {
                continue;
            }
            let a = self.plan_area[p];
            if flag & 1 != 0 {
                s.hard_area_m2 += a;
                s.hard_force_n += self.plan_force[p];
            } else {
                s.soft_area_m2 += a;
                s.soft_force_n += self.plan_force[p];
            }
            if a > 0.0 {
                s.max_pressure_pa = s.max_pressure_pa.max(self.plan_force[p] / a);
            }
        }
        s
    }

    /// A top-view raster (`cells` x `cells` over the base) of the contact pressure now.
    pub fn pressure_map(&mut self, stage: &str, cells: usize) -> PressureMap {
        self.classify_plan();
        let cells = cells.max(1);
        let half = 0.5 * self.mesh_base_m();
        let d = 2.0 * half / cells as f64;
        let mut force = vec![0.0; cells * cells];
        let mut area = vec![0.0; cells * cells];
        let mut hard = vec![false; cells * cells];
        // A plan position on a cell edge (or corner) is shared equally by the cells that meet
        // there, so the raster keeps the symmetry of the mesh.
        let split = |u: f64| -> [(usize, f64); 2] {
            let r = u.round();
            if (u - r).abs() < 1e-9 && r >= 1.0 && (r as usize) < cells {
                [(r as usize - 1, 0.5), (r as usize, 0.5)]
            } else {
                [((u.max(0.0) as usize).min(cells - 1), 1.0), (0, 0.0)]
            }
        };
        for p in 0..self.plan_flag.len() {
            let [x, y] = self.plan_xy[p];
            for (i, wi) in split((x + half) / d) {
                for (j, wj) in split((y + half) / d) {
                    let w = wi * wj;
                    if w == 0.0 {
                        continue;
                    }
                    let c = j * cells + i;
                    area[c] += w * self.plan_area[p];
                    force[c] += w * self.plan_force[p];
                    hard[c] |= self.plan_flag[p] & 1 != 0;
                }
            }
        }
        // Cells that hold no plan position (where the skewed facet mesh is coarser than the
        // raster, near the apex and along the diagonals) take the nearest positions (ties
        // shared, so the map keeps the mesh's symmetry): a contact zone has no holes, and
        // cells whose positions carry no force stay "no contact".
        for j in 0..cells {
            for i in 0..cells {
                let c = j * cells + i;
                if area[c] > 0.0 {
                    continue;
                }
                let (cx, cy) = (-half + (i as f64 + 0.5) * d, -half + (j as f64 + 0.5) * d);
                let dist2 = |p: usize| {
                    let [x, y] = self.plan_xy[p];
                    (x - cx) * (x - cx) + (y - cy) * (y - cy)
                };
                let nearest = (0..self.plan_xy.len())
                    .map(dist2)
                    .fold(f64::INFINITY, f64::min);
                let tied = nearest * (1.0 + 1e-9);
                for p in (0..self.plan_xy.len()).filter(|&p| dist2(p) <= tied) {
                    area[c] += self.plan_area[p];
                    force[c] += self.plan_force[p];
                    hard[c] |= self.plan_flag[p] & 1 != 0;
                }
            }
        }
        let pressure_pa = force
            .iter()
            .zip(&area)
            .map(|(&f, &a)| if f > 0.0 && a > 0.0 { f / a } else { f64::NAN })
            .collect();
        PressureMap {
            stage: stage.to_string(),
            time_s: self.clock.time_s,
            x0_m: -half,
            y0_m: -half,
            dx_m: d,
            dy_m: d,
            nx: cells,
            ny: cells,
            pressure_pa,
            hard,
        }
    }

    fn mesh_base_m(&self) -> f64 {
        let mut m: f64 = 0.0;
        for &[x, y] in &self.plan_xy {
            m = m.max(x.abs()).max(y.abs());
        }
        2.0 * m
    }

    /// Volumetric strain and zz stress of hex `e` of set `set` (0: M1, 1: M2).
    pub fn element_state(&self, set: usize, e: usize) -> (f64, f64) {
        let j = self.elem_of_hex[e] as usize;
        (
            self.blocks[set].volumetric_strain(j),
            self.blocks[set].stress_zz(j),
        )
    }

    /// Contact pressure on every node of [`Patch::nodes`] at the current positions, Pa: the
    /// penalty force of a facet node in contact over the plan area its column carries (the
    /// tributary area of the pressure maps); 0 for the nodes not in contact. Writes
    /// `out[..nodes.len()]`.
    pub fn contact_pressure_into(&self, out: &mut [f64]) {
        out[..self.nodes.len()].fill(0.0);
        for i in 0..self.contact.len() {
            let n = self.contact.node(i);
            let column = self.plan_of[n % self.set_nodes] as usize;
            let area = self.plan_area[column];
            if area > 0.0 {
                out[n] = self.contact.stiffness(i)
                    * self.contact.compression(i, &self.nodes, &self.plate)
                    / area;
            }
        }
    }

    /// Plan position (x, y) of the centroid of hex `e`, m.
    pub fn hex_centre_xy(&self, e: usize) -> [f64; 2] {
        let h = &self.mesh.hexes[e];
        let mut c = [0.0; 2];
        for &k in &h[..4] {
            c[0] += 0.25 * self.mesh.x[k as usize];
            c[1] += 0.25 * self.mesh.y[k as usize];
        }
        c
    }

    /// Trigger of every spall event and whether it fired.
    pub fn pending_spalls(&self) -> usize {
        self.schedule.pending()
    }
}

/// Penetration from which a fracture-law event may fire, m: the depth below the apex
/// (`apex_z`) of the second-highest level of plan-position (node-column) tops, where the
/// contact first spreads past the nodes that touched first (the pyramid's apex, a wedge's
/// ridge). Before it the contact force is those nodes' penalty force, whose ratio to `d^n`
/// is unbounded as d goes to 0 (see [`SpallSchedule::set_law_arm_depth_m`]).
fn law_arm_depth_m(z: &[f64], plan_of: &[u32], positions: usize, apex_z: f64) -> f64 {
    let mut top = vec![f64::NEG_INFINITY; positions];
    for (i, &p) in plan_of.iter().enumerate() {
        top[p as usize] = top[p as usize].max(z[i]);
    }
    let first = top.iter().map(|t| apex_z - t).fold(f64::INFINITY, f64::min);
    let level = 1e-6 * (apex_z - top.iter().cloned().fold(f64::INFINITY, f64::min)).abs();
    let second = top
        .iter()
        .map(|t| apex_z - t)
        .filter(|&d| d > first + level.max(1e-12))
        .fold(f64::INFINITY, f64::min);
    if second.is_finite() {
        second.max(0.0)
    } else {
        0.0
    }
}

/// The plate of a patch, its lower surface at `z_lower_m` above the patch origin.
fn build_plate(config: &PlateConfig, base_m: f64, z_lower_m: f64) -> Result<Plate, SolverError> {
    let err = |e: crate::plate::PlateError| SolverError::Setup(format!("plate: {e}"));
    Ok(match config {
        // The rigid panel's mass belongs to the body that drives it: none here.
        PlateConfig::Rigid => Plate::Rigid(
            RigidPlate::new([base_m * 1.001, base_m * 1.001], [0.0, 0.0], z_lower_m, 0.0)
                .map_err(err)?,
        ),
        PlateConfig::Elastic { mesh, material } => {
            let half = 0.5 * base_m;
            let [sx, sy] = mesh.size_m;
            if 0.5 * sx < half || 0.5 * sy < half {
                return Err(SolverError::Setup(format!(
                    "plate: size {sx} x {sy} m does not cover the {base_m} m base of the process surface"
                )));
            }
            let mut p = MindlinPlate::new(*mesh, *material, z_lower_m + 0.5 * material.thickness_m)
                .map_err(err)?;
            for n in mesh.corner_nodes() {
                p.prescribe_velocity(n, 0.0).map_err(err)?;
            }
            Plate::Elastic(Box::new(p))
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{FacetSet, ProcessSurface};
    use crate::plate::{PlateMaterial, PlateMesh};
    use crate::spall::{SpallEvent, SpallTrigger};

    /// A coarse paper-like patch (elastic plate) with one spall during the run.
    fn config() -> PatchConfig {
        PatchConfig {
            geometry: ProcessSurface {
                element_size_m: 0.12,
                ..ProcessSurface::paper()
            },
            m1: CrushableFoam::paper_m1(0.1),
            m2: CrushableFoam::paper_m2(0.1),
            split_mass: false,
            plate: PlateConfig::Elastic {
                mesh: PlateMesh {
                    nx: 20,
                    ny: 20,
                    size_m: [3.2, 3.2],
                    centre_xy: [0.0, 0.0],
                },
                material: PlateMaterial::paper(),
            },
            contact_penalty: 0.1,
            solver: SolverParams::default(),
            layer_ties: crate::contact::LayerTies::SharedNodes,
            in_plane_stress: false,
            spalls: vec![SpallEvent {
                trigger: SpallTrigger::Time(6.0e-4),
                kill: vec![FacetId::new(FacetSet::M1, 1, 0)],
            }],
            initial_gap_m: 0.0,
        }
    }

    /// Runs `steps` steps crushing at 3 m/s; returns the patch and the force history.
    fn run(mut patch: Patch, steps: usize) -> (Patch, Vec<f64>) {
        patch.start_plate(-3.0).unwrap();
        let mut forces = Vec::with_capacity(steps);
        for _ in 0..steps {
            let s = patch.step(-3.0).expect("the patch steps");
            patch.apply_due_spalls(0.0).unwrap();
            forces.push(s.force_n);
        }
        (patch, forces)
    }

    fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool")
            .install(f)
    }

    /// A spall books what leaves with the facet (the kinetic energy of its nodes and the
    /// elastic energy of its dead penalty contacts) as `removed_j`, so the energy account
    /// does not jump at the spall.
    #[test]
    fn a_spall_books_the_energy_it_removes() {
        let mut patch = Patch::new(&config()).unwrap();
        patch.start_plate(-3.0).unwrap();
        let mut before = None;
        for _ in 0..2000 {
            patch.step(-3.0).unwrap();
            let (contact, ke) = (
                patch.contact.energy(&patch.nodes, &patch.plate),
                patch.nodes.kinetic_energy(),
            );
            let removed = patch.energy.removed_j;
            if patch.apply_due_spalls(0.0).unwrap() > 0 {
                before = Some((contact, ke, removed));
                break;
            }
        }
        let (contact, ke, removed) = before.expect("the spall fired");
        let after = patch.contact.energy(&patch.nodes, &patch.plate);
        let expected = (contact - after) + (ke - patch.nodes.kinetic_energy());
        let booked = patch.energy.removed_j - removed;
        assert!(
            contact - after > 0.0 && (booked - expected).abs() <= 1e-12 * contact,
            "booked {booked:.6e} J, expected {expected:.6e} J (dead springs {:.6e} J)",
            contact - after
        );
        // The balance right after the spall is that of the step before, within 0.1 %.
        let b0 = patch.energy.balance_error();
        patch.step(-3.0).unwrap();
        let b1 = patch.energy.balance_error();
        assert!(
            (b1 - b0).abs() < 1e-3,
            "balance {:.4} % before, {:.4} % after the spall",
            100.0 * b0,
            100.0 * b1
        );
    }

    /// Each sector's share of the contact force sums to the force, and with the -y face's
    /// hard ice spalled the force on it is the crushed ice's alone.
    #[test]
    fn sector_forces_sum_to_the_contact_force() {
        let mut c = config();
        c.spalls = vec![SpallEvent {
            trigger: SpallTrigger::Time(0.0),
            kill: vec![FacetId::new(FacetSet::M1, 1, 3)],
        }];
        let mut patch = Patch::new(&c).unwrap();
        assert_eq!(patch.set_mesh().sectors(), 4);
        patch.start_plate(-3.0).unwrap();
        let mut f = Vec::new();
        for _ in 0..600 {
            patch.step(-3.0).unwrap();
        }
        patch.sector_forces_into(&mut f);
        let total = patch.force_n();
        let sum: f64 = f.iter().sum();
        assert!(total > 1e5, "contact developed: {total} N");
        assert!(
            (sum / total - 1.0).abs() < 1e-12,
            "sectors {f:?} sum {sum} vs {total} N"
        );
        // The +x and -x faces are mirror images about the spalled -y face: equal shares;
        // the +y face, opposite, about the same; the spalled one much less.
        assert!((f[2] / f[0] - 1.0).abs() < 1e-6, "faces 0 and 2: {f:?}");
        assert!((f[1] / f[0] - 1.0).abs() < 0.1, "faces 0 and 1: {f:?}");
        assert!(f[3] < 0.5 * f[0], "the -y face lost its hard ice: {f:?}");
        assert!(patch.is_dead(&FacetId::new(FacetSet::M1, 1, 3)));
        assert!(!patch.is_dead(&FacetId::new(FacetSet::M1, 1, 0)));
        assert!(
            !patch.is_dead(&FacetId::new(FacetSet::M1, 9, 0)),
            "no such facet"
        );
        assert_eq!(patch.rim_contact_s(), None, "no contact at the rim yet");
    }

    #[test]
    fn the_sets_step_stack_by_stack() {
        let patch = Patch::new(&config()).unwrap();
        assert!(
            HexBlock::is_stacked(&patch.blocks),
            "the pyramid mesh must be recognised as stacked columns"
        );
        // Element bookkeeping goes through the permutation: a hex and its element agree.
        for e in [0, 17, patch.mesh.hexes.len() - 1] {
            let j = patch.elem_of_hex[e] as usize;
            assert_eq!(patch.hex_of_elem[j] as usize, e);
            let mesh_conn = patch.mesh.hexes[e];
            assert_eq!(
                patch.blocks[0].conn[j], mesh_conn,
                "M1 element {j} is hex {e}"
            );
        }
    }

    #[test]
    fn stacked_steps_match_block_by_block_steps() {
        let steps = 400;
        let a = Patch::new(&config()).unwrap();
        let mut b = Patch::new(&config()).unwrap();
        HexBlock::unstack(&mut b.blocks);
        assert!(!HexBlock::is_stacked(&b.blocks));
        let (a, fa) = in_pool(1, || run(a, steps));
        let (b, fb) = in_pool(1, || run(b, steps));
        assert_eq!(
            a.spall_records().len(),
            1,
            "the spall must fire during the run"
        );
        let peak = fb.iter().cloned().fold(0.0, f64::max);
        assert!(
            peak > 2.0e4,
            "contact must be well developed: peak force {peak} N"
        );
        for (k, (x, y)) in fa.iter().zip(&fb).enumerate() {
            assert!(
                (x - y).abs() <= 1e-9 * peak,
                "step {k}: stacked force {x} N vs block-by-block {y} N"
            );
        }
        for (name, x, y) in [
            ("internal", a.energy.internal_j, b.energy.internal_j),
            ("hourglass", a.energy.hourglass_j, b.energy.hourglass_j),
            ("damping", a.energy.damping_j, b.energy.damping_j),
            ("kinetic", a.energy.kinetic_j, b.energy.kinetic_j),
        ] {
            assert!(
                (x - y).abs() <= 1e-9 * a.energy.external_work_j.abs(),
                "{name} energy: stacked {x} J vs block-by-block {y} J"
            );
        }
        let dz = a
            .nodes
            .z
            .iter()
            .zip(&b.nodes.z)
            .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
        assert!(dz <= 1e-12, "node positions differ by {dz} m");
        assert!(
            (a.stable_dt() - b.stable_dt()).abs() <= 1e-12 * b.stable_dt(),
            "stable step {} s vs {} s",
            a.stable_dt(),
            b.stable_dt()
        );
        assert!(
            a.energy.balance_error().abs() < 0.01,
            "energy balance error {}",
            a.energy.balance_error()
        );
    }

    /// The node integration within the stacked pass gives the node state of the separate
    /// integration bit for bit (free, fixed and prescribed nodes), its energy sums to
    /// rounding, and stops on a non-finite velocity at the same node.
    #[test]
    fn integrating_within_the_pass_equals_integrating_after_it() {
        let (p, _) = in_pool(2, || run(Patch::new(&config()).unwrap(), 300));
        assert!(
            HexBlock::is_stacked(&p.blocks) && !p.nodes.any_planar,
            "the pass integrates the nodes"
        );
        let params = p.params.element;
        let dt = p.clock.dt_prev_s;
        for case in ["free", "prescribed", "non-finite", "non-finite, prescribed"] {
            let (mut b1, mut n1) = (p.blocks.clone(), p.nodes.clone());
            if case == "prescribed" {
                // A moving node of each set, and a fixed base node of set 0 set moving.
                let n = p.set_nodes;
                n1.prescribe(5, [0.0, 0.0, -0.7]);
                n1.prescribe(n + 5, [0.0, 0.0, 0.3]);
                n1.prescribe(0, [0.0, 0.0, 0.1]);
            }
            n1.clear_forces();
            if case.starts_with("non-finite") {
                // In the second set near the start and in the first set further on: the
                // error names the lowest node, wherever the passes meet them.
                let far = p.set_nodes - 20;
                n1.fz[p.set_nodes + 7] = f64::NAN;
                n1.fz[far] = f64::INFINITY;
                if case == "non-finite, prescribed" {
                    n1.prescribe(3, [0.0, 0.0, 0.2]);
                }
            }
            let (mut b2, mut n2) = (b1.clone(), n1.clone());
            let fused = in_pool(2, || {
                HexBlock::step_pair(&mut b1, &mut n1, dt, 0.9 * dt, &params, 0.0, 1)
            });
            let apart = in_pool(2, || {
                HexBlock::compute_pair_forces(&mut b2, &mut n2, dt, &params, 0.0, 1).and_then(|s| {
                    crate::solver::integrate_nodes(&mut n2, 0.9 * dt, 0.0, 1).map(|n| (s, n))
                })
            });
            if case.starts_with("non-finite") {
                let (e1, e2) = (fused.unwrap_err(), apart.unwrap_err());
                assert_eq!(
                    e1.to_string(),
                    e2.to_string(),
                    "{case}: the same non-finite node"
                );
                let far = (p.set_nodes - 20).to_string();
                assert!(
                    e1.to_string().contains(&far),
                    "{case}: the lowest bad node {far}: {e1}"
                );
                continue;
            }
            let ((s1, k1), (s2, k2)) = (fused.unwrap(), apart.unwrap());
            assert_eq!(s1, s2, "{case}: element sums");
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&n1.z), bits(&n2.z), "{case}: positions");
            assert_eq!(bits(&n1.vz), bits(&n2.vz), "{case}: velocities");
            assert!(k2.kinetic_j > 0.0, "{case}: the nodes move");
            assert!(
                (k1.kinetic_j - k2.kinetic_j).abs() <= 1e-13 * k2.kinetic_j,
                "{case}: kinetic energy {} J within the pass, {} J after it",
                k1.kinetic_j,
                k2.kinetic_j
            );
            let w = k2.constraint_work_j;
            assert!(
                (k1.constraint_work_j - w).abs() <= 1e-13 * w.abs().max(1e-30),
                "{case}: constraint work {} J against {w} J",
                k1.constraint_work_j
            );
            if case == "prescribed" {
                assert!(w != 0.0, "prescribed nodes do work");
            }
        }
        // Every SIMD level: the same node state and the same energy sums, bit for bit.
        let mut first = None;
        for level in crate::lanes::SimdLevel::detect().and_lower() {
            let (mut b, mut n) = (p.blocks.clone(), p.nodes.clone());
            HexBlock::use_simd(&mut b, level);
            n.clear_forces();
            let (_, k) = in_pool(2, || {
                HexBlock::step_pair(&mut b, &mut n, dt, dt, &params, 0.0, 1).unwrap()
            });
            let got = (k.kinetic_j.to_bits(), k.constraint_work_j.to_bits(), n.vz);
            match &first {
                None => first = Some(got),
                Some(want) => assert!(&got == want, "{}: not the same bits", level.name()),
            }
        }
    }

    #[test]
    fn serial_and_parallel_steps_are_bitwise_identical() {
        let steps = 250;
        let (a, fa) = in_pool(1, || run(Patch::new(&config()).unwrap(), steps));
        let (b, fb) = in_pool(2, || run(Patch::new(&config()).unwrap(), steps));
        let (c, fc) = in_pool(2, || run(Patch::new(&config()).unwrap(), steps));
        assert_eq!(fa, fb, "force history: 1 thread vs 2 threads");
        assert_eq!(fb, fc, "force history: two runs on 2 threads");
        assert_eq!(a.nodes.fz, b.nodes.fz, "node forces: 1 thread vs 2 threads");
        assert_eq!(
            a.nodes.z, b.nodes.z,
            "node positions: 1 thread vs 2 threads"
        );
        assert_eq!(a.energy, b.energy, "energy account: 1 thread vs 2 threads");
        assert_eq!(b.energy, c.energy, "energy account: two runs on 2 threads");
        assert_eq!(a.stable_dt(), b.stable_dt(), "stable step: 1 vs 2 threads");
    }

    #[test]
    fn paired_two_lane_pass_equals_scalar_pass_bitwise() {
        // Snapshots of a crushing run (capped stresses with shear, one facet spalled).
        let mut patch = Patch::new(&config()).unwrap();
        patch.start_plate(-3.0).unwrap();
        let mut compared = 0;
        for k in 0..240 {
            patch.step(-3.0).unwrap();
            patch.apply_due_spalls(0.0).unwrap();
            if k % 60 != 59 {
                continue;
            }
            let dt = patch.clock.dt_prev_s;
            let params = patch.params.element;
            let mut out = Vec::new();
            for paired in [true, false] {
                let mut blocks = patch.blocks.clone();
                let mut nodes = patch.nodes.clone();
                nodes.clear_forces();
                let s = HexBlock::pair_forces(
                    &mut blocks,
                    &mut nodes,
                    dt,
                    None,
                    &params,
                    0.0,
                    0,
                    paired,
                )
                .unwrap();
                out.push((s, nodes.fz, blocks));
            }
            let (a, b) = (&out[0], &out[1]);
            assert_eq!(
                a.0, b.0,
                "step {k}: energies and stable step, paired vs scalar"
            );
            assert_eq!(a.1, b.1, "step {k}: node forces, paired vs scalar");
            for set in 0..2 {
                for e in 0..a.2[set].len() {
                    let (x, y) = (&a.2[set], &b.2[set]);
                    assert_eq!(x.stress(e), y.stress(e), "set {set} element {e} stress");
                    assert_eq!(x.volume(e), y.volume(e), "set {set} element {e} volume");
                    assert_eq!(x.work_j(e), y.work_j(e), "set {set} element {e} work");
                }
            }
            let capped_with_shear = (0..a.2[0].len())
                .filter(|&e| {
                    let s = a.2[0].stress(e);
                    s[2] < -1.0e5 && (s[4] != 0.0 || s[5] != 0.0)
                })
                .count();
            assert!(
                capped_with_shear > 20,
                "the snapshot must have loaded elements with shear ({capped_with_shear})"
            );
            compared += 1;
        }
        assert_eq!(compared, 4);
    }
}
