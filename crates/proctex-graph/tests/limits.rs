//! Work limits: size, depth and cost bounds give clear errors before any work is done.

use proctex_graph::limits::{estimate, MAX_DEPTH, MAX_NODES};
use proctex_graph::{parse, Budget, CompileOptions, ErrorKind, Graph};

/// A chain `n0 → n1 → … → n{len−1}` of alternating `abs` and one-octave `fractal` nodes
/// ending in a Perlin noise: its inputs nest `len` nodes deep.
fn chain(len: usize) -> String {
    let mut s = String::from("format = \"proctex/1\"\n\n[outputs.out]\nnode = \"n0\"\n");
    for i in 0..len - 1 {
        let next = i + 1;
        if i % 2 == 0 {
            s.push_str(&format!(
                "\n[nodes.n{i}]\ntype = \"abs\"\nsource = {{ ref = \"n{next}\" }}\n"
            ));
        } else {
            s.push_str(&format!(
                "\n[nodes.n{i}]\ntype = \"fractal\"\noctaves = 1\nsource = {{ ref = \"n{next}\" }}\n"
            ));
        }
    }
    s.push_str(&format!("\n[nodes.n{}]\ntype = \"perlin\"\n", len - 1));
    s
}

/// A fractal of a fractal … (`levels` deep) of 24 octaves each over Perlin noise.
fn nested_fractals(levels: usize) -> String {
    let mut s = String::from("format = \"proctex/1\"\n\n[outputs.out]\nnode = \"f0\"\n");
    for i in 0..levels {
        s.push_str(&format!(
            "\n[nodes.f{i}]\ntype = \"fractal\"\noctaves = 24\nsource = {{ ref = \"{}\" }}\n",
            if i + 1 == levels {
                "base".to_string()
            } else {
                format!("f{}", i + 1)
            }
        ));
    }
    s.push_str("\n[nodes.base]\ntype = \"perlin\"\n");
    s
}

#[test]
fn a_chain_twenty_thousand_deep_is_refused_with_the_node_named() {
    let doc = parse(&chain(20_001), Some("deep.toml")).unwrap();
    let e = Graph::compile(&doc).unwrap_err();
    assert_eq!(e.kind, ErrorKind::LimitExceeded, "{e}");
    assert_eq!(e.node.as_deref(), Some("n0"), "{e}");
    assert!(e.message.contains("20001 nodes deep"), "{e}");
    assert!(
        e.message.contains(&format!("the limit is {MAX_DEPTH}")),
        "{e}"
    );
    assert!(e.message.contains("n0 -> n1 -> n2"), "{e}");
    // The location points at the node's table.
    assert_eq!(e.file.as_deref(), Some("deep.toml"));
    assert!(e.line.is_some(), "{e}");
    // Validation alone (no compile) gives the same error.
    assert_eq!(proctex_graph::validate::validate(&doc).unwrap_err(), e);
}

#[test]
fn a_chain_at_the_depth_limit_compiles_and_evaluates_on_a_small_stack() {
    let text = chain(MAX_DEPTH);
    // A spawned thread's default stack is 2 MiB; the limit keeps validation and
    // compilation of the deepest admitted graph inside it.
    let v = std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(move || {
            let doc = parse(&text, None).unwrap();
            let g = Graph::compile(&doc).unwrap();
            g.output(None)
                .unwrap()
                .program
                .eval_point([0.3, 0.7, 0.0, 0.0])[0]
        })
        .unwrap()
        .join()
        .unwrap();
    assert!(v.is_finite() && v >= 0.0, "{v}");
    let one_more = parse(&chain(MAX_DEPTH + 1), None).unwrap();
    let e = Graph::compile(&one_more).unwrap_err();
    assert_eq!(e.kind, ErrorKind::LimitExceeded, "{e}");
}

#[test]
fn inline_nodes_count_towards_the_depth() {
    // n0's input holds an inline abs whose input refers to a chain of MAX_DEPTH − 1 more:
    // MAX_DEPTH + 1 in all.
    let mut text = chain(MAX_DEPTH - 1).replace("node = \"n0\"", "node = \"top\"");
    text.push_str(
        "\n[nodes.top]\ntype = \"abs\"\nsource = { type = \"abs\", source = { ref = \"n0\" } }\n",
    );
    let e = Graph::compile(&parse(&text, None).unwrap()).unwrap_err();
    assert_eq!(e.kind, ErrorKind::LimitExceeded, "{e}");
    assert_eq!(e.node.as_deref(), Some("top"), "{e}");
    assert!(
        e.message.contains(&format!("{} nodes deep", MAX_DEPTH + 1)),
        "{e}"
    );
}

#[test]
fn cycles_are_still_reported_in_deep_documents() {
    let text = chain(2_000).replace(
        "[nodes.n1999]\ntype = \"perlin\"\n",
        "[nodes.n1999]\ntype = \"abs\"\nsource = { ref = \"n1000\" }\n",
    );
    let e = Graph::compile(&parse(&text, None).unwrap()).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Cycle, "{e}");
    assert!(
        e.message.starts_with("reference cycle: n1000 -> n1001"),
        "{e}"
    );
    assert!(e.message.ends_with("n1999 -> n1000"), "{e}");
    assert_eq!(e.node.as_deref(), Some("n1999"));
    assert_eq!(e.key.as_deref(), Some("source"));
}

#[test]
fn the_node_count_is_bounded() {
    let mut s = String::from("format = \"proctex/1\"\n\n[outputs.out]\nnode = \"n0\"\n");
    for i in 0..=MAX_NODES {
        s.push_str(&format!("[nodes.n{i}]\ntype = \"perlin\"\n"));
    }
    let e = Graph::compile(&parse(&s, None).unwrap()).unwrap_err();
    assert_eq!(e.kind, ErrorKind::LimitExceeded, "{e}");
    assert!(
        e.message.contains(&format!(
            "{} nodes; the limit is {MAX_NODES}",
            MAX_NODES + 1
        )),
        "{e}"
    );
}

#[test]
fn nested_fractals_over_the_budget_are_refused_with_the_estimate() {
    // Two levels: 24 × 24 octaves of Perlin noise, about 1 200 units: admitted.
    let two = parse(&nested_fractals(2), None).unwrap();
    assert!(Graph::compile(&two).is_ok());
    // Three levels: 24³ ≈ 14 000 noise evaluations per sample.
    let three = parse(&nested_fractals(3), None).unwrap();
    let upper = estimate(&three, three.node("f0").unwrap());
    // 49 units per two-level fractal per outer octave, plus the outer octaves' domains.
    assert_eq!(upper, 49.0 + 24.0 * (49.0 + 24.0 * (49.0 + 24.0)));
    let started = std::time::Instant::now();
    let e = Graph::compile(&three).unwrap_err();
    assert_eq!(e.kind, ErrorKind::LimitExceeded, "{e}");
    assert_eq!(e.node.as_deref(), Some("f0"), "{e}");
    assert!(e.message.contains("output 'out'"), "{e}");
    assert!(e.message.contains("an estimated 43 273 units"), "{e}");
    assert!(e.message.contains("the budget is 4 096"), "{e}");
    // Refused after at most a budget's worth of compiling.
    assert!(started.elapsed().as_secs_f64() < 5.0);
    // A larger budget admits it, and the program runs what was estimated.
    let options = CompileOptions {
        budget: Budget::scaled(16.0),
        ..Default::default()
    };
    let g = Graph::compile_with(&three, &options).unwrap();
    let out = g.output(None).unwrap();
    let ops = out.program.len() as f64;
    assert!(
        (upper / 2.0..=upper).contains(&ops),
        "{ops} operations, estimate {upper}"
    );
    assert!(out.program.eval_point([0.1, 0.2, 0.0, 0.0])[0].is_finite());
}

#[test]
fn shared_subgraphs_are_counted_once() {
    // x_{k+1} = x_k + x_k, 40 deep: the upper bound doubles at every level, but the program
    // (memoised) holds one add per level, so the compile passes the budget check.
    let mut s = String::from("format = \"proctex/1\"\n\n[outputs.out]\nnode = \"x0\"\n");
    for i in 0..40 {
        s.push_str(&format!(
            "\n[nodes.x{i}]\ntype = \"add\"\na = {{ ref = \"x{n}\" }}\nb = {{ ref = \"x{n}\" }}\n",
            n = i + 1
        ));
    }
    s.push_str("\n[nodes.x40]\ntype = \"perlin\"\n");
    let doc = parse(&s, None).unwrap();
    assert!(estimate(&doc, doc.node("x0").unwrap()) > 1.0e12);
    let g = Graph::compile(&doc).unwrap();
    assert!(g.output(None).unwrap().program.len() < 100);
}

#[test]
fn a_huge_simulation_is_refused_before_it_runs() {
    let text = "format = \"proctex/1\"\n\n[nodes.rd]\ntype = \"reaction_diffusion\"\nsize = 2048\nsteps = 1000000\n\n[outputs.out]\nnode = \"rd\"\n";
    let started = std::time::Instant::now();
    let e = Graph::compile(&parse(text, Some("rd.toml")).unwrap()).unwrap_err();
    assert!(started.elapsed().as_secs_f64() < 1.0, "the simulation ran");
    assert_eq!(e.kind, ErrorKind::LimitExceeded, "{e}");
    assert_eq!(e.node.as_deref(), Some("rd"));
    assert_eq!(e.key.as_deref(), Some("steps"));
    assert_eq!((e.line, e.column), (Some(6), Some(9)), "{e}");
    assert!(
        e.message
            .contains("a 2048² grid simulated for 1000000 steps needs 4.19e12 units"),
        "{e}"
    );
    assert!(e.message.contains("the budget is 10 000 000 000"), "{e}");
}

#[test]
fn simulations_count_at_every_place_they_are_compiled() {
    // A 64² × 1 000-step simulation (4.1·10⁶ cell updates) is admitted by a budget of 10⁷
    // setup units; as the source of a 3-octave fractal it is simulated three times.
    let text = "format = \"proctex/1\"\n\n[nodes.rd]\ntype = \"reaction_diffusion\"\nsize = 64\nsteps = 1000\n\n[nodes.f]\ntype = \"fractal\"\noctaves = 3\nsource = { ref = \"rd\" }\n\n[outputs.out]\nnode = \"f\"\n\n[outputs.plain]\nnode = \"rd\"\n";
    let doc = parse(text, None).unwrap();
    let options = CompileOptions {
        budget: Budget {
            setup_cost: 1.0e7,
            ..Budget::DEFAULT
        },
        ..Default::default()
    };
    let e = Graph::compile_with(&doc, &options).unwrap_err();
    assert_eq!(e.kind, ErrorKind::LimitExceeded, "{e}");
    assert!(
        e.message.contains(
            "a 64² grid simulated for 1000 steps needs 4 096 000 units of work to compile \
             (12 288 000 in the document so far); the budget is 10 000 000"
        ),
        "{e}"
    );
}

#[test]
fn dense_impulse_noise_in_a_fractal_is_over_budget() {
    let text = "format = \"proctex/1\"\n\n[nodes.g]\ntype = \"gabor\"\ndimensions = 3\ndensity = 64.0\n\n[nodes.f]\ntype = \"fractal\"\noctaves = 24\nsource = { ref = \"g\" }\n\n[outputs.out]\nnode = \"f\"\n";
    let doc = parse(text, None).unwrap();
    // 64 impulses in each of 27 cells: 432 units a sample, 24 times.
    assert_eq!(
        estimate(&doc, doc.node("f").unwrap()),
        49.0 + 24.0 * (1.0 + 432.0)
    );
    let e = Graph::compile(&doc).unwrap_err();
    assert_eq!(e.kind, ErrorKind::LimitExceeded, "{e}");
}

#[test]
fn budget_scaling() {
    assert_eq!(Budget::scaled(1.0), Budget::DEFAULT);
    assert_eq!(Budget::scaled(2.0).sample_cost, 8192.0);
    assert_eq!(Budget::scaled(0.5).setup_cost, 5.0e9);
    assert_eq!(Budget::scaled(f64::NAN), Budget::DEFAULT);
    assert_eq!(Budget::scaled(-1.0), Budget::DEFAULT);
}
