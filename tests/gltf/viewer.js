// viewer.html's module: loads ?file=URL with three.js's GLTFLoader, looks through the file's
// first camera (its aspect set from the canvas, ?w= by ?h=), poses any animation at ?t=
// seconds (default 0), and renders two frames: lit (a hemisphere light and the file's own
// lights) and a silhouette (everything under a node whose extras say sylva_class "tree"
// white, its leaves keeping their alpha test and texture's alpha; all else black, on black).
// window.sylvaResult holds the frames as PNG data URLs and what three.js found in the file;
// its state (and body's data-state) ends "done" or "error".
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";

const q = new URLSearchParams(location.search);
const url = q.get("file");
const w = Number(q.get("w") || 480);
const h = Number(q.get("h") || 270);
const t = Number(q.get("t") || 0);
// ?mipmaps=0: alpha-tested textures sampled without mipmaps (a diagnosis: a mip chain made by
// plain averaging thins a far leaf's alpha below the cutoff, so distant leaves vanish).
const mipmaps = q.get("mipmaps") !== "0";
const result = { state: "loading", warnings: [], errors: [] };
window.sylvaResult = result;

// What three.js says while it loads the file (unsupported extensions, bad data) goes to the test.
for (const level of ["warn", "error"]) {
    const original = console[level].bind(console);
    console[level] = (...args) => {
        (level === "warn" ? result.warnings : result.errors).push(args.map(String).join(" "));
        original(...args);
    };
}
window.addEventListener("error", (e) => result.errors.push(`uncaught: ${e.message}`));

function finish(state) {
    result.state = state;
    document.body.dataset.state = state;
}

function classOf(object) {
    for (let o = object; o; o = o.parent) {
        if (o.userData && typeof o.userData.sylva_class === "string") return o.userData.sylva_class;
    }
    return "";
}

// A material that draws white where the original draws at all: its alpha test, texture
// (alpha only), opacity and sidedness kept; skinning and instancing come with MeshBasicMaterial.
const whites = new Map();
function whiteFor(m) {
    if (!whites.has(m)) {
        const masked = m.alphaTest > 0;
        const s = new THREE.MeshBasicMaterial({ color: 0xffffff, map: masked ? m.map : null, alphaTest: m.alphaTest, side: m.side, opacity: m.opacity });
        s.onBeforeCompile = (shader) => {
            shader.fragmentShader = shader.fragmentShader.replace("#include <alphatest_fragment>", "#include <alphatest_fragment>\n\tdiffuseColor.rgb = vec3(1.0);");
        };
        whites.set(m, s);
    }
    return whites.get(m);
}
const blacks = new Map();
function blackFor(m) {
    if (!blacks.has(m)) blacks.set(m, new THREE.MeshBasicMaterial({ color: 0x000000, side: m.side, alphaTest: m.alphaTest, map: m.alphaTest > 0 ? m.map : null }));
    return blacks.get(m);
}

try {
    if (!url) throw new Error("no ?file= given");
    const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true, alpha: false });
    renderer.setPixelRatio(1);
    renderer.setSize(w, h);
    document.body.appendChild(renderer.domElement);
    const gl = renderer.getContext();
    const dbg = gl.getExtension("WEBGL_debug_renderer_info");
    result.gl_renderer = dbg ? gl.getParameter(dbg.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);

    const t0 = performance.now();
    const gltf = await new GLTFLoader().loadAsync(url);
    result.load_ms = performance.now() - t0;
    const root = gltf.scene;

    const camera = gltf.cameras[0];
    if (!camera) throw new Error("the file has no camera");
    if (camera.isPerspectiveCamera) {
        result.camera = { type: "perspective", fov_deg: camera.fov, aspect_in_file: camera.aspect, near: camera.near, far: camera.far };
        camera.aspect = w / h;
    } else {
        result.camera = { type: "orthographic", xmag: camera.right, ymag: camera.top, near: camera.near, far: camera.far };
        camera.left = (-camera.top * w) / h;
        camera.right = (camera.top * w) / h;
    }
    camera.updateProjectionMatrix();
    result.animations = gltf.animations.map((a) => ({ name: a.name, duration: a.duration, tracks: a.tracks.length }));
    if (gltf.animations.length) {
        const mixer = new THREE.AnimationMixer(root);
        for (const clip of gltf.animations) mixer.clipAction(clip).play();
        mixer.setTime(t);
    }
    root.updateMatrixWorld(true);

    const stats = { meshes: 0, instanced_meshes: 0, instances: 0, skinned_meshes: 0, tree_meshes: 0, ground_meshes: 0, other_meshes: 0,
        tree_nodes: 0, tree_records: 0, ground_nodes: 0, directional_lights: 0, other_lights: 0, materials: {} };
    root.traverse((o) => {
        if (o.userData.sylva_class === "tree") {
            stats.tree_nodes++;
            stats.tree_records += Array.isArray(o.userData.trees) ? o.userData.trees.length : 1;
        }
        if (o.userData.sylva_class === "ground") stats.ground_nodes++;
        if (o.isDirectionalLight) stats.directional_lights++;
        else if (o.isLight) stats.other_lights++;
        if (!o.isMesh) return;
        stats.meshes++;
        if (!mipmaps) {
            for (const m of Array.isArray(o.material) ? o.material : [o.material]) {
                if (m.alphaTest > 0 && m.map) { m.map.generateMipmaps = false; m.map.minFilter = THREE.LinearFilter; m.map.needsUpdate = true; }
            }
        }
        if (o.isInstancedMesh) { stats.instanced_meshes++; stats.instances += o.count; }
        if (o.isSkinnedMesh) stats.skinned_meshes++;
        const c = classOf(o);
        if (c === "tree") stats.tree_meshes++;
        else if (c === "ground") stats.ground_meshes++;
        else stats.other_meshes++;
        for (const m of Array.isArray(o.material) ? o.material : [o.material]) {
            stats.materials[m.name || "(unnamed)"] = { alphaTest: m.alphaTest, transparent: m.transparent, doubleSided: m.side === THREE.DoubleSide,
                map: !!m.map, map_has_image: !!(m.map && m.map.image), class: c };
        }
    });
    result.stats = stats;

    // (a) lit: a hemisphere light besides the file's own.
    const lit = new THREE.Scene();
    lit.background = new THREE.Color(0.53, 0.66, 0.82);
    lit.add(new THREE.HemisphereLight(0xdde8ff, 0x40502a, 1.2));
    lit.add(root);
    const t1 = performance.now();
    renderer.render(lit, camera);
    result.lit = renderer.domElement.toDataURL("image/png");

    // (b) silhouette: trees white, the rest black, background black.
    root.traverse((o) => {
        if (!o.isMesh) return;
        const tree = classOf(o) === "tree";
        const swap = (m) => (tree ? whiteFor(m) : blackFor(m));
        o.material = Array.isArray(o.material) ? o.material.map(swap) : swap(o.material);
    });
    lit.background = new THREE.Color(0, 0, 0);
    renderer.toneMapping = THREE.NoToneMapping;
    renderer.render(lit, camera);
    result.silhouette = renderer.domElement.toDataURL("image/png");
    result.render_ms = performance.now() - t1;
    finish("done");
} catch (e) {
    result.errors.push(`failed: ${e && e.stack ? e.stack : e}`);
    finish("error");
}
