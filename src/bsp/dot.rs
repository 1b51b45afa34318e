//! The tree as Graphviz DOT, drawn the way textbooks draw BSP trees.

use std::io::{self, Write};

use super::BspTree;

impl BspTree {
    /// Writes the tree as a Graphviz digraph: one box per node with its plane
    /// `A x + B y + C z + D = 0`, its fragments (and their face ids, for small nodes) and
    /// its depth; edges to the front child are solid and labelled "front", to the back
    /// child dashed and labelled "back". Render with `dot -Tpng tree.dot -o tree.png`.
    pub fn write_dot(&self, title: &str, out: &mut impl Write) -> io::Result<()> {
        writeln!(out, "digraph bsp {{")?;
        writeln!(out, "  label=\"{} ({})\";", escape(title), self.heuristic())?;
        writeln!(out, "  labelloc=t;")?;
        writeln!(
            out,
            "  node [shape=box, fontname=\"Helvetica\", fontsize=10];"
        )?;
        writeln!(out, "  edge [fontname=\"Helvetica\", fontsize=9];")?;
        for (i, node) in self.nodes().iter().enumerate() {
            // `+ 0.0` turns -0.0 into 0.0, which reads better.
            let plane = self.node_plane(super::NodeId(i as u32));
            let n = plane.normal() + glam::DVec3::ZERO;
            let d = plane.d() + 0.0;
            let faces: Vec<String> = self
                .node_fragments(super::NodeId(i as u32))
                .map(|f| f.face().0.to_string())
                .collect();
            let faces = if faces.is_empty() {
                "free plane".to_owned()
            } else if faces.len() <= 6 {
                format!("faces {}", faces.join(", "))
            } else {
                format!("{} fragments", faces.len())
            };
            writeln!(
                out,
                "  n{i} [label=\"#{i}  depth {}\\n{:.3}x {:+.3}y {:+.3}z {:+.3} = 0\\n{faces}\"];",
                node.depth(),
                n.x,
                n.y,
                n.z,
                d
            )?;
            if let Some(front) = node.front() {
                writeln!(out, "  n{i} -> n{} [label=\"front\"];", front.0)?;
            }
            if let Some(back) = node.back() {
                writeln!(out, "  n{i} -> n{} [label=\"back\", style=dashed];", back.0)?;
            }
        }
        writeln!(out, "}}")
    }
}

fn escape(s: &str) -> String {
    s.replace('\\', "\\\\").replace('"', "\\\"")
}
