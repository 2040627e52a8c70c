fn main() {
    let path = std::env::args().nth(1).expect("case");
    let t = std::time::Instant::now();
    let model = drillstring::Model::from_file(std::path::Path::new(&path)).unwrap();
    println!("nodes {} elements {} free {} bw {}", model.mesh.nodes.len(), model.mesh.elements.len(), model.dofs.free_count(), model.dofs.half_bandwidth);
    let s = drillstring::statics::solve(&model.case, &model.mesh, &model.dofs);
    match s {
        Ok(s) => println!("iters {} res {:e} hook {} torque {} contacts {} pen {:e} stages {:?} time {:?}", s.iterations, s.residual, s.hook_load, s.surface_torque, s.contact_count(), s.max_penetration, s.lambda_stages, t.elapsed()),
        Err(e) => println!("ERR {e} {:?}", t.elapsed()),
    }
}
