//! `bspaint export`: a scene written as OBJ with its MTL, face ids kept.

use std::path::{Path, PathBuf};

use clap::Args;

use bspaint::output::write_atomically;
use bspaint::scene::export_obj;

use super::CliError;
use super::args::SceneArgs;

/// Arguments of `bspaint export`.
#[derive(Args, Debug)]
pub struct ExportArgs {
    #[command(flatten)]
    scene: SceneArgs,

    /// The OBJ file to write; its materials go to the same name with the extension .mtl.
    #[arg(short, long, default_value = "out.obj", value_name = "FILE")]
    output: PathBuf,
}

/// Writes the scene's OBJ and MTL files and prints a summary line.
pub fn run(args: &ExportArgs) -> Result<(), CliError> {
    let scene = args.scene.load()?;
    let mtl_path = materials_path(&args.output)?;
    let mtl_name = mtl_path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let export = export_obj(&scene, &mtl_name);
    // The materials first: an OBJ whose library is missing would load grey. If the OBJ
    // then cannot be written, the library alone is taken away again.
    write_atomically(&mtl_path, export.mtl.as_bytes())?;
    if let Err(e) = write_atomically(&args.output, export.obj.as_bytes()) {
        let _ = std::fs::remove_file(&mtl_path);
        return Err(e.into());
    }
    println!(
        "scene={} faces={} polygons={} vertices={} materials={} output={} materials_file={}",
        scene.name(),
        export.faces,
        scene.polygons().len(),
        export.vertices,
        scene.materials().len(),
        args.output.display(),
        mtl_path.display(),
    );
    Ok(())
}

/// The MTL file beside an OBJ file: the same name with the extension .mtl, which must be
/// another file than the OBJ itself.
fn materials_path(obj: &Path) -> Result<PathBuf, CliError> {
    let mtl = obj.with_extension("mtl");
    if mtl == obj || obj.file_name().is_none() {
        return Err(CliError::Usage(format!(
            "{}: the OBJ file needs a name that is not .mtl (its materials go to NAME.mtl)",
            obj.display()
        )));
    }
    Ok(mtl)
}
