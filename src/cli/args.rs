//! Arguments shared by several subcommands, and their value parsers.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use glam::DVec3;

use bspaint::bsp::BuildOptions;
use bspaint::camera::{CameraError, DEFAULT_FOV_Y};
use bspaint::output::{FormatError, ImageFormat};
use bspaint::raster::{AaMethod, DepthPrecision, EdgeStyle, PaintOrder, SampleCount};
use bspaint::scene::{AnimatedScene, Opacity};
use bspaint::{
    Camera, CameraSettings, Heuristic, PaintOptions, Scene, SceneOptions, Shading, Tolerance,
};

use super::CliError;

/// The scene to load and how to prepare it.
#[derive(Args, Debug, Clone)]
pub struct SceneArgs {
    /// An OBJ file, or a built-in scene: teapot, bunny, cube, cyclic, crossing, seed, ...
    /// (see the README), a generated one such as terrain:40, or an animated one: orbit, or
    /// a .json description.
    #[arg(default_value = "teapot", value_name = "SCENE")]
    pub scene: String,

    /// The "on the plane" tolerance in scene units [default: 1e-6 of the scene's
    /// bounding-box diagonal].
    #[arg(long, value_name = "EPS", value_parser = parse_positive)]
    pub tolerance: Option<f64>,

    /// The time in seconds an animated scene (orbit, or a .json description) is posed at;
    /// static scenes are the same at every time.
    #[arg(long, value_name = "T", default_value_t = 0.0, value_parser = parse_finite, allow_hyphen_values = true)]
    pub time: f64,
}

impl SceneArgs {
    /// Loads the scene, printing its warnings to stderr.
    pub fn load(&self) -> Result<Scene, CliError> {
        load_scene_at(&self.scene, self.tolerance, self.time)
    }

    /// Loads the scene posed at `--time`, with its parts and motions if it is animated
    /// (read once, for the methods that merge moving objects per frame).
    pub fn load_with_animation(&self) -> Result<(Scene, Option<AnimatedScene>), CliError> {
        let options = SceneOptions {
            tolerance: self.tolerance.and_then(Tolerance::new),
            time: self.time,
        };
        let Some(animated) = bspaint::scene::load_animated(&self.scene, &options) else {
            return Ok((self.load()?, None));
        };
        let animated = animated?;
        let scene = animated.pose(self.time, &options)?;
        print_warnings(&scene);
        Ok((scene, Some(animated)))
    }
}

/// A scene's loading warnings, on stderr.
fn print_warnings(scene: &Scene) {
    for warning in scene.warnings() {
        eprintln!("warning: {warning}");
    }
}

/// Loads a scene by name or path with an optional absolute tolerance; warnings to stderr.
pub fn load_scene(scene: &str, tolerance: Option<f64>) -> Result<Scene, CliError> {
    load_scene_at(scene, tolerance, 0.0)
}

/// [`load_scene`], an animated scene posed at `time` seconds.
pub fn load_scene_at(scene: &str, tolerance: Option<f64>, time: f64) -> Result<Scene, CliError> {
    let options = SceneOptions {
        tolerance: tolerance.and_then(Tolerance::new),
        time,
    };
    let scene = bspaint::scene::load(scene, &options)?;
    print_warnings(&scene);
    Ok(scene)
}

/// How the tree is built.
#[derive(Args, Debug, Clone)]
pub struct BuildArgs {
    /// Splitter heuristic: fewest-splits, sampled:K, weighted:W, pilot:W (fewest fragments,
    /// slow), fast-pilot:W (nearly as few, about 5x weighted:W's build), balanced, first,
    /// random.
    #[arg(long, default_value = "fewest-splits", value_name = "H")]
    pub heuristic: Heuristic,

    /// Seed for the heuristics that draw random candidates.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,

    /// Stop with an error rather than make more fragments than this.
    #[arg(long, value_name = "N", default_value_t = BuildOptions::DEFAULT_MAX_FRAGMENTS)]
    pub max_fragments: usize,

    /// Use the heuristic's planes only (an auto-partition). By default the scene is first
    /// divided by free axis-aligned planes through gaps between its polygons' bounding
    /// boxes, which cut nothing, and the parts are built in parallel: a height field is
    /// then never split, and parts apart never split each other.
    #[arg(long)]
    pub no_separation: bool,
}

impl BuildArgs {
    /// The build options for a scene.
    pub fn options(&self, scene: &Scene) -> BuildOptions {
        BuildOptions {
            heuristic: self.heuristic,
            seed: self.seed,
            max_fragments: self.max_fragments,
            separate: !self.no_separation,
            ..BuildOptions::for_scene(scene)
        }
    }
}

/// Camera flags, shared by every subcommand that draws. Anything not given is chosen to
/// frame the scene.
#[derive(Args, Debug, Clone, Default)]
pub struct CameraArgs {
    /// Eye position [default: in front, right and above the scene, framing it].
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    pub eye: Option<DVec3>,

    /// The point looked at [default: the centre of the scene's bounding box].
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    pub target: Option<DVec3>,

    /// The direction that points to the top of the image [default: 0,1,0].
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    pub up: Option<DVec3>,

    /// Vertical field of view in degrees.
    #[arg(long, value_name = "DEG", default_value_t = DEFAULT_FOV_Y)]
    pub fov: f64,

    /// Image size in pixels.
    #[arg(long, value_name = "WxH", value_parser = parse_size, default_value = "800x600")]
    pub size: (u32, u32),

    /// Near clipping distance [default: just before the scene as seen from the eye].
    #[arg(long, value_name = "N", value_parser = parse_positive)]
    pub near: Option<f64>,

    /// Far clipping distance [default: just past the scene as seen from the eye].
    #[arg(long, value_name = "F", value_parser = parse_positive)]
    pub far: Option<f64>,

    /// An orthographic camera (glOrtho) whose view volume is H scene units high and as
    /// wide as the image's aspect; --fov is then ignored.
    #[arg(long, value_name = "H", value_parser = parse_positive, allow_hyphen_values = true)]
    pub ortho: Option<f64>,
}

impl CameraArgs {
    /// The settings these flags give.
    pub fn settings(&self) -> CameraSettings {
        CameraSettings {
            eye: self.eye,
            target: self.target,
            up: self.up,
            fov_y_degrees: Some(self.fov),
            size: Some(self.size),
            near: self.near,
            far: self.far,
            ortho: self.ortho,
        }
    }

    /// The camera for a scene: with neither `--eye` nor `--target`, from the scene's own
    /// default view if it has one (`city:N` stands in a street), else framing it.
    pub fn camera(&self, scene: &Scene) -> Result<Camera, CameraError> {
        let mut settings = self.settings();
        if let (None, None, Some((eye, target))) =
            (settings.eye, settings.target, scene.default_view())
        {
            settings.eye = Some(eye);
            settings.target = Some(target);
        }
        settings.resolve(scene.bounds())
    }
}

/// `--shade`.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShadeArg {
    /// Material colour times a two-sided headlight Lambert term.
    Flat,
    /// The material colour Kd exactly, round(255 * Kd), no lighting.
    Unlit,
    /// Face-id colours (id + 1 as 24-bit RGB) on black, no anti-aliasing.
    Id,
}

impl From<ShadeArg> for Shading {
    fn from(s: ShadeArg) -> Self {
        match s {
            ShadeArg::Flat => Shading::Flat,
            ShadeArg::Unlit => Shading::Unlit,
            ShadeArg::Id => Shading::FaceId,
        }
    }
}

/// How the pictures are drawn: shading, anti-aliasing, background, culling, opacity.
#[derive(Args, Debug, Clone)]
pub struct StyleArgs {
    /// How to colour the polygons.
    #[arg(long, value_enum, default_value = "flat")]
    pub shade: ShadeArg,

    /// Anti-aliased edges (the default for flat and unlit shading; never for id images).
    #[arg(long, overrides_with = "no_aa")]
    pub aa: bool,

    /// Hard edges, no anti-aliasing.
    #[arg(long, overrides_with = "aa")]
    pub no_aa: bool,

    /// Background colour as RRGGBB hex (id images are always on black).
    #[arg(long, value_name = "RRGGBB", value_parser = parse_colour, default_value = "FFFFFF")]
    pub background: [u8; 3],

    /// Skip polygons facing away from the eye (painters only; never where a translucent
    /// face is seen, since back faces show through it).
    #[arg(long)]
    pub cull_back_faces: bool,

    /// How opaque pictures are anti-aliased. `masks` (the default): each pixel is --samples
    /// samples, and each fragment takes only those no nearer one took, so nothing hidden
    /// shows along an occluding edge. `saturate`: saturating exact-area coverage, exact
    /// along long straight edges, but a hidden surface takes the free share of a pixel
    /// where a nearer edge crosses it (a halo of the far side). `tiny-skia`: tiny-skia's own anti-aliased fill
    /// back to front, each fragment blended over what is drawn, so that what lies behind
    /// leaks through every edge fragments share (seams); never front to back. Translucent
    /// pictures always composite 16-sample masks.
    #[arg(long, value_enum, value_name = "METHOD", conflicts_with = "no_aa")]
    pub aa_method: Option<AaMethodArg>,

    /// Samples a pixel with --aa-method masks: 4 (a rotated grid), 16 or 64; more samples,
    /// finer coverage and a slower frame.
    #[arg(
        long,
        value_name = "N",
        default_value = "16",
        value_parser = parse_samples,
        conflicts_with_all = ["no_aa", "saturate"]
    )]
    pub samples: SampleCount,

    /// Short for --aa-method saturate.
    #[arg(long, conflicts_with_all = ["no_aa", "aa_method"])]
    pub saturate: bool,

    /// Masks are the default now: the flag that asked for them is still accepted, so that
    /// older command lines run.
    #[arg(long, hide = true, conflicts_with_all = ["no_aa", "saturate", "aa_method"])]
    pub sample_masks: bool,

    /// The painter's drawing order; the picture is the same either way. `front-to-back`
    /// (the default) walks the tree nearest first and skips every subtree and fragment
    /// whose pixels are already covered, writing each pixel once: much faster where much
    /// is hidden (a city's streets), and no slower on a single mesh. `back-to-front` fills
    /// every fragment, farthest first: the reference it is tested against. Translucent
    /// pictures and --edges are always drawn back to front.
    #[arg(long, value_enum, default_value = "front-to-back")]
    pub order: OrderArg,

    /// Every material's opacity replaced by A, from 0 (invisible) to 1 (opaque) [default:
    /// each material's MTL `d`, or 1 - `Tr`].
    #[arg(long, value_name = "A", value_parser = parse_opacity, allow_hyphen_values = true)]
    pub opacity: Option<Opacity>,

    #[command(flatten)]
    pub edges: EdgeArgs,
}

/// `--edges` and its style.
#[derive(Args, Debug, Clone, Default)]
pub struct EdgeArgs {
    /// Draw each face's own outline (never the lines splitting made), hidden lines
    /// removed: each outline is drawn right after its face, so anything nearer covers it.
    /// Painter methods only.
    #[arg(long)]
    pub edges: bool,

    /// The outline colour as RRGGBB hex (with --edges).
    #[arg(long, value_name = "RRGGBB", value_parser = parse_colour, default_value = "000000")]
    pub edge_colour: [u8; 3],

    /// The outline width in pixels (with --edges).
    #[arg(long, value_name = "PX", value_parser = parse_positive, default_value_t = 1.0)]
    pub edge_width: f64,
}

impl EdgeArgs {
    /// The edge style asked for, if any.
    pub fn style(&self) -> Option<EdgeStyle> {
        self.edges.then_some(EdgeStyle {
            colour: self.edge_colour,
            width: self.edge_width,
        })
    }
}

impl StyleArgs {
    /// The paint options these flags give.
    pub fn options(&self) -> PaintOptions {
        PaintOptions {
            shading: self.shade.into(),
            anti_alias: !self.no_aa,
            aa_method: self.aa_method(),
            order: match self.order {
                OrderArg::BackToFront => PaintOrder::BackToFront,
                OrderArg::FrontToBack => PaintOrder::FrontToBack,
            },
            background: self.background,
            cull_back_faces: self.cull_back_faces,
            opacity: self.opacity,
            edges: self.edges.style(),
        }
    }
}

impl StyleArgs {
    /// The anti-aliasing method the flags ask for.
    fn aa_method(&self) -> AaMethod {
        match (self.saturate, self.aa_method) {
            (true, _) | (false, Some(AaMethodArg::Saturate)) => AaMethod::Saturate,
            (false, Some(AaMethodArg::TinySkia)) => AaMethod::TinySkia,
            (false, Some(AaMethodArg::Masks) | None) => AaMethod::Masks(self.samples),
        }
    }
}

/// `--aa-method`: how opaque pictures are anti-aliased.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum AaMethodArg {
    /// Per-pixel sample masks, front to back (--samples of them).
    Masks,
    /// Saturating exact-area coverage, front to back.
    Saturate,
    /// tiny-skia's anti-aliased fill, back to front.
    TinySkia,
}

/// `--samples`: 4, 16 or 64.
fn parse_samples(text: &str) -> Result<SampleCount, String> {
    let samples: u32 = text
        .parse()
        .map_err(|_| format!("{text:?} is not a number of samples: expected 4, 16 or 64"))?;
    SampleCount::from_samples(samples)
        .ok_or_else(|| format!("{samples} samples a pixel: expected 4, 16 or 64"))
}

/// `--order`: the painter's drawing order.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum OrderArg {
    /// Farthest first, every fragment filled (tiny-skia): the reference.
    BackToFront,
    /// Nearest first, hidden fragments and subtrees skipped, each pixel written once.
    FrontToBack,
}

/// `--depth`: the z-buffer's depth precision.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum DepthArg {
    /// 32-bit float depth, as a typical GPU depth buffer.
    F32,
    /// 64-bit float depth.
    F64,
}

impl From<DepthArg> for DepthPrecision {
    fn from(d: DepthArg) -> Self {
        match d {
            DepthArg::F32 => DepthPrecision::F32,
            DepthArg::F64 => DepthPrecision::F64,
        }
    }
}

/// Output file flags.
#[derive(Args, Debug, Clone)]
pub struct OutputArg {
    /// The file to write: .png (pixels), .svg or .pdf (vectors: each fragment a path in
    /// painter's order, hidden surfaces right in any viewer).
    #[arg(short, long, default_value = "out.png", value_name = "FILE")]
    pub output: PathBuf,

    /// The format, where the extension does not say (it must agree where it does).
    #[arg(long, value_enum, value_name = "FORMAT")]
    pub format: Option<FormatArg>,
}

impl OutputArg {
    /// The format to write in.
    pub fn format(&self) -> Result<ImageFormat, FormatError> {
        ImageFormat::for_path(&self.output, self.format.map(ImageFormat::from))
    }
}

/// `--format`.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum FormatArg {
    /// A PNG image.
    Png,
    /// An SVG document.
    Svg,
    /// A one-page PDF, W x H points.
    Pdf,
}

impl From<FormatArg> for ImageFormat {
    fn from(f: FormatArg) -> Self {
        match f {
            FormatArg::Png => ImageFormat::Png,
            FormatArg::Svg => ImageFormat::Svg,
            FormatArg::Pdf => ImageFormat::Pdf,
        }
    }
}

/// `X,Y,Z` with any real numbers, e.g. `-4,2,10`.
pub fn parse_vec3(s: &str) -> Result<DVec3, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let [x, y, z] = parts[..] else {
        return Err(format!("expected X,Y,Z (three numbers), got {s:?}"));
    };
    let number = |t: &str| {
        t.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("{t:?} is not a finite number"))
    };
    Ok(DVec3::new(number(x)?, number(y)?, number(z)?))
}

/// `WxH`, e.g. `1280x720`.
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("expected WxH, e.g. 800x600, got {s:?}"))?;
    let side = |t: &str| {
        t.trim()
            .parse::<u32>()
            .ok()
            .filter(|&v| (1..=Camera::MAX_SIDE).contains(&v))
            .ok_or_else(|| format!("{t:?} is not a size from 1 to {}", Camera::MAX_SIDE))
    };
    Ok((side(w)?, side(h)?))
}

/// A finite positive number.
pub fn parse_positive(s: &str) -> Result<f64, String> {
    s.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite() && *v > 0.0)
        .ok_or_else(|| format!("{s:?} is not a positive number"))
}

/// A finite number.
pub fn parse_finite(s: &str) -> Result<f64, String> {
    s.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| format!("{s:?} is not a finite number"))
}

/// An opacity: a number from 0 to 1.
pub fn parse_opacity(s: &str) -> Result<Opacity, String> {
    s.trim()
        .parse::<f32>()
        .ok()
        .and_then(Opacity::new)
        .ok_or_else(|| format!("{s:?} is not an opacity from 0 to 1"))
}

/// `RRGGBB` in hex, with or without a leading `#`.
pub fn parse_colour(s: &str) -> Result<[u8; 3], String> {
    let hex = s.strip_prefix('#').unwrap_or(s);
    let bad = || format!("expected a colour as RRGGBB hex, e.g. FFFFFF, got {s:?}");
    if hex.len() != 6 || !hex.is_ascii() {
        return Err(bad());
    }
    let byte = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).map_err(|_| bad());
    Ok([byte(0)?, byte(2)?, byte(4)?])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_values_as_typed() {
        assert_eq!(parse_vec3("-4,2,10"), Ok(DVec3::new(-4.0, 2.0, 10.0)));
        assert_eq!(
            parse_vec3(" 1e3, -0.5 ,0"),
            Ok(DVec3::new(1000.0, -0.5, 0.0))
        );
        assert!(parse_vec3("1,2").is_err());
        assert!(parse_vec3("1,2,nan").is_err());
        assert_eq!(parse_size("1280x720"), Ok((1280, 720)));
        assert!(parse_size("0x10").is_err());
        assert!(parse_size("12").is_err());
        assert_eq!(parse_colour("#10FFa0"), Ok([0x10, 0xFF, 0xA0]));
        assert!(parse_colour("FFF").is_err());
        assert!(parse_positive("-1").is_err());
        assert_eq!(parse_opacity("0.25").map(Opacity::get), Ok(0.25));
        for bad in ["1.5", "-0.1", "nan", "half", ""] {
            assert!(parse_opacity(bad).is_err(), "{bad}");
        }
    }
}
