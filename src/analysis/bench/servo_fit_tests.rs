//! Unit tests of the servo fit's metrology hold.
use super::*;

#[test]
fn metrology_sets_u_from_m_minus_2r_and_names_a_bad_edge() {
    let d = Design::default();
    let r = d.edges.radius_um;
    let (held, u) = hold_to_metrology(&d, &[30.0, 31.0, 32.0, 33.0]).unwrap();
    for i in 0..4 {
        assert!((held.edges.overlap_um[i] - (30.0 + i as f64 - 2.0 * r[i])).abs() < 1e-12);
        assert!((u[i] - held.edges.overlap_um[i]).abs() < 1e-12);
    }
    let e = hold_to_metrology(&d, &[30.0, 1e4, 32.0, 33.0])
        .unwrap_err()
        .to_string();
    assert!(e.contains("edge b") && e.contains("10000"), "{e}");
    let e = hold_to_metrology(&d, &[1.0, 2.0]).unwrap_err().to_string();
    assert!(e.contains("this design has one body: give 4 values"), "{e}");
    let mut t = d.clone();
    t.tandem = Some(crate::design::TandemSection::default());
    t.tandem.as_mut().unwrap().body2 = Some(crate::design::Body2Section::default());
    let b2 = t.tandem.as_mut().unwrap().body2.as_mut().unwrap();
    b2.edges = Some(crate::design::EdgesOverride {
        overlap_um: Some([10.0; 4]),
        ..Default::default()
    });
    let e = hold_to_metrology(&t, &[30.0; 4]).unwrap_err().to_string();
    assert!(
        e.contains("body 2 has overlaps of its own: give 8 values"),
        "{e}"
    );
    let (held, u) =
        hold_to_metrology(&t, &[30.0, 30.0, 30.0, 30.0, 24.0, 24.0, 24.0, 24.0]).unwrap();
    assert_eq!(u.len(), 8);
    let r2 = held.body2().edges.radius_um;
    assert!((held.body2().edges.overlap_um[1] - (24.0 - 2.0 * r2[1])).abs() < 1e-12);
}
