//! CSV sink: header, rows, flushed per batch, append on resume.

mod common;

use ballast_io::CsvSink;

#[test]
fn rows_are_on_disk_after_each_flush() {
    let d = common::temp_dir("csv");
    let p = d.join("trace.csv");
    let mut s = CsvSink::create(&p, &["step", "kind", "x_m", "f_n"]).unwrap();
    assert_eq!(std::fs::read_to_string(&p).unwrap(), "step,kind,x_m,f_n\n");
    s.row(&[&1u64, &"clump", &0.1, &1.5e-7]).unwrap();
    s.row(&[&2u64, &"a,b", &-0.0, &f64::NAN]).unwrap();
    s.flush().unwrap();
    // not dropped: the rows are readable now, as after a kill
    let text = std::fs::read_to_string(&p).unwrap();
    assert_eq!(
        text,
        "step,kind,x_m,f_n\n1,clump,0.1,1.5e-7\n2,\"a,b\",-0,NaN\n"
    );
    // wrong field count
    let e = s.row(&[&1u64]).unwrap_err().to_string();
    assert!(
        e.contains("trace.csv") && e.contains("1 fields, the header has 4"),
        "{e}"
    );
    s.row_f64(&[3.0, 4.0, 1e300, 1.0 / 3.0]).unwrap();
    drop(s);
    let text = std::fs::read_to_string(&p).unwrap();
    let last = text.lines().last().unwrap();
    let v: Vec<f64> = last.split(',').map(|x| x.parse().unwrap()).collect();
    assert_eq!(v[3].to_bits(), (1.0f64 / 3.0).to_bits());
    assert_eq!(v[2], 1e300);
}

#[test]
fn floats_round_trip_exactly() {
    let d = common::temp_dir("csv-float");
    let p = d.join("curve.csv");
    let vals = [
        0.1 + 0.2,
        1e-300,
        5e-324,
        123_456_789.123_456_78,
        -2.5e-5,
        1e15,
        9.999e14,
    ];
    let mut s = CsvSink::create(&p, &["v"]).unwrap();
    for v in vals {
        s.row_f64(&[v]).unwrap();
    }
    s.flush().unwrap();
    let text = std::fs::read_to_string(&p).unwrap();
    for (line, v) in text.lines().skip(1).zip(vals) {
        assert_eq!(
            line.parse::<f64>().unwrap().to_bits(),
            v.to_bits(),
            "{line}"
        );
        assert!(line.len() < 26, "short: {line}");
    }
}

#[test]
fn append_checks_header_and_repairs_a_cut_line() {
    let d = common::temp_dir("csv-append");
    let p = d.join("energy.csv");
    std::fs::write(&p, "step,e_j\n1,0.5\n2,0.2").unwrap(); // last line without newline
    let mut s = CsvSink::append(&p, &["step", "e_j"]).unwrap();
    assert_eq!(s.rows(), 2);
    s.row(&[&3u64, &0.25]).unwrap();
    s.flush().unwrap();
    assert_eq!(
        std::fs::read_to_string(&p).unwrap(),
        "step,e_j\n1,0.5\n2,0.2\n3,0.25\n"
    );
    let e = CsvSink::append(&p, &["step", "other"])
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("energy.csv") && e.contains("expected 'step,other'"),
        "{e}"
    );
    // a missing file is created with its header
    let q = d.join("new.csv");
    CsvSink::append(&q, &["a"]).unwrap();
    assert_eq!(std::fs::read_to_string(&q).unwrap(), "a\n");
}
