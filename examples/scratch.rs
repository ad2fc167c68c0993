use valve_designer::analysis::*;
use valve_designer::design::presets;
fn main() {
    for name in presets::names() {
        let d = presets::load(name).unwrap();
        let servo = d.to_servo().unwrap();
        let t = std::time::Instant::now();
        let c = curves::static_curves(&servo, 401).unwrap();
        let el = t.elapsed();
        let f = figures::figures(&servo, &c, &FigureOptions::default()).unwrap();
        println!("{name}: {:?} stats {:?}", el, c.stats);
        println!("{f:#?}");
        for k in [0, 100, 190, 195, 200, 205, 210, 300, 400] {
            println!("{:7.2}% Q={:8.4} L/min P1={:6.2} P2={:6.2} leak={:.5} v={:8.3}", c.opening_pct[k], c.load_flow_m3_s[k]*6e4, c.p1_pa[k]/1e5, c.p2_pa[k]/1e5, c.leakage_m3_s[k]*6e4, c.speed_m_s[k]*1e3);
        }
    }
}
