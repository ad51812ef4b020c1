//! Writes the scene XML of an object with its pre-shapes (development aid).
fn main() {
    let name = std::env::args().nth(1).unwrap_or("can".into());
    let w = synergrasp_env::World::new(&Default::default(), &name).unwrap();
    for (i, k) in w.keyframes.iter().enumerate() {
        eprintln!("{i}: {}", k.name);
    }
    print!("{}", w.xml);
}
