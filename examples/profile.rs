use std::time::Instant;
fn main() {
    let path = std::env::args().nth(1).expect("case");
    let model = drillstring::Model::from_file(std::path::Path::new(&path)).unwrap();
    let t = Instant::now();
    let s = drillstring::statics::solve(&model.case, &model.mesh, &model.dofs).unwrap();
    println!("static {:?} iters {}", t.elapsed(), s.iterations);
    let t = Instant::now();
    let sys = drillstring::basis::SystemMatrices::new(&model, &s);
    println!("system {:?}", t.elapsed());
    let t = Instant::now();
    let ks = sys.stiffness.symmetric_part();
    println!("sym {:?}", t.elapsed());
    let t = Instant::now();
    let p = drillstring::modal::lowest_eigenpairs(&ks, &sys.mass, 12).unwrap();
    println!("eigen {:?} cycles {}", t.elapsed(), p.cycles);
    let t = Instant::now();
    let e = drillstring::kind::EnergySplit::new(&model, &p.vectors);
    println!("energy {:?} {}", t.elapsed(), e.mass.len());
    let t = Instant::now();
    let f = ks.ldlt().unwrap();
    println!("ldlt {:?} {}", t.elapsed(), f.negative_count());
    let t = Instant::now();
    let f = ks.lu().unwrap();
    println!("lu {:?}", t.elapsed()); drop(f);
}
