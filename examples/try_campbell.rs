fn main() {
    let path = std::env::args().nth(1).expect("case");
    let t = std::time::Instant::now();
    let model = drillstring::Model::from_file(std::path::Path::new(&path)).unwrap();
    let s = drillstring::statics::solve(&model.case, &model.mesh, &model.dofs).unwrap();
    let t1 = t.elapsed();
    let sys = drillstring::basis::SystemMatrices::new(&model, &s);
    let b = drillstring::basis::ModalBasis::new(&model, &sys).unwrap();
    let t2 = t.elapsed();
    println!("basis {} modes, cycles {}, sturm {:?}, res {:e}", b.len(), b.solver_cycles, b.sturm, b.max_residual);
    for (f, k) in b.frequencies_hz().iter().zip(&b.kinds) { println!("  {f:.5} {} {:.3} {:.3} {:.3}", k.kind.letter(), k.n_f, k.n_t, k.n_l); }
    let red = drillstring::campbell::ReducedSystem::new(&model, &sys, &b);
    let c = drillstring::campbell::campbell(&model, &red, &b, 2, &|_, _| {}).unwrap();
    let t3 = t.elapsed();
    println!("static {t1:?} basis {t2:?} campbell {t3:?} buckled {}", c.buckled_at_rest);
    for sp in [0usize, 10, 20, 30, 40, 50, 60] { if sp < c.speeds.len() { let s = &c.speeds[sp]; print!("{} rpm:", s.speed_rpm); for m in &s.modes { print!(" {:.3}{}{}", m.frequency_hz, m.kind.kind.letter(), if m.stable() {""} else {"*"}); } println!(); } }
    for cs in &c.critical_speeds { println!("crit track {} {:.2} rpm {:.4} Hz {:?}", cs.track, cs.speed_rpm, cs.frequency_hz, cs.kind); }
    for r in &c.instabilities { println!("unstable track {} {:?} {:.2}..{:.2} refined {}", r.track, r.kind, r.from_rpm, r.to_rpm, r.onset_refined); }
}
