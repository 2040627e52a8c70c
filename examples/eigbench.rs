use faer::Mat;
fn main() {
    for n in [10usize, 50, 100] {
        let m = Mat::<f64>::from_fn(n, n, |i, j| if i == j { 1.0 } else { 0.0 });
        let c = Mat::<f64>::from_fn(n, n, |i, j| 0.01 * ((i * 7 + j * 3) % 11) as f64 - if i == j {0.0} else {0.0});
        let k = Mat::<f64>::from_fn(n, n, |i, j| if i == j { (i + 1) as f64 } else { 0.001 * ((i + 2 * j) % 5) as f64 });
        let t = std::time::Instant::now();
        for _ in 0..5 { let _ = drillstring::modal::quadratic_eigen(&m, &c, &k).unwrap(); }
        println!("n {n}: {:?} per solve", t.elapsed() / 5);
        let a = Mat::<f64>::from_fn(2*n, 2*n, |i, j| ((i * 13 + j * 7) % 17) as f64 / 17.0);
        let t = std::time::Instant::now();
        for _ in 0..5 { let _ = a.eigen().unwrap(); }
        println!("   real eigen (right only) {:?}", t.elapsed() / 5);
    }
}
