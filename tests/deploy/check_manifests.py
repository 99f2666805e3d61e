"""deploy/k8s parses as Kubernetes objects and agrees with the server and the proxy config.

* Every built-in object is checked field by field against the Kubernetes API models of the
  official Python client (Debian's python3-kubernetes): unknown fields, wrong types and
  missing required fields fail. The KEDA ScaledObject is checked against KEDA's fields.
* `kubectl kustomize` renders base and overlays and the rendered objects are checked
  (Debian 12's kubectl 1.20 renders a copy in its older spelling: legacy_copy). Without a
  kubectl only the base files and the overlays' patch targets are checked, and with
  SYLVA_REQUIRE_TOOLS=1 (the test command) a missing kubectl fails.
* Ports, paths and names agree: probes hit routes the server serves on the port it listens
  on, the scrape and the autoscaler use the metrics port and a metric the server exports,
  nginx listens where the Service sends clients and proxies to Sylva's port, limits agree.
"""
import json
import os
import re
import shutil
import subprocess
import tempfile

import yaml

from deploy_common import K8S, Checks, manifests, read

c = Checks("manifests")
http_server = read("server/http/http_server.cpp")
metrics_src = read("server/api/src/metrics.cpp")
served = set(re.findall(r'Get\("(/[a-z.]*)"', http_server))
exported = set(re.findall(r"# TYPE (sylva_[a-z_]+) ", metrics_src))
c.check({"/healthz", "/readyz", "/metrics"} <= served, f"the server serves /healthz, /readyz, /metrics (found {sorted(served)})")

# --- schema of built-in kinds, from the Kubernetes Python client's models ------------------
try:
    import kubernetes.client as kc

    api_client = kc.ApiClient()
except ImportError:  # pragma: no cover - the package is in deploy/packages-build.txt
    kc = None
    c.check(False, "python3-kubernetes is installed (deploy/packages-build.txt)")

QUANTITY_KEYS = {"limits", "requests", "sizeLimit"}


def check_type(value, type_name, path, key):
    if value is None:
        return
    if type_name.startswith("list["):
        if c.check(isinstance(value, list), f"{path}: a list"):
            for i, v in enumerate(value):
                check_type(v, type_name[5:-1], f"{path}[{i}]", key)
    elif type_name.startswith("dict("):
        inner = type_name[5:-1].split(", ", 1)[1]
        if c.check(isinstance(value, dict), f"{path}: a map"):
            for k, v in value.items():
                check_type(v, inner, f"{path}.{k}", key)
    elif type_name == "str":
        ok = isinstance(value, str) or (key in QUANTITY_KEYS and isinstance(value, (int, float)) and not isinstance(value, bool))
        c.check(ok, f"{path}: a string, not {value!r}")
    elif type_name == "int":
        c.check(isinstance(value, int) and not isinstance(value, bool), f"{path}: an integer, not {value!r}")
    elif type_name == "bool":
        c.check(isinstance(value, bool), f"{path}: true or false, not {value!r}")
    elif type_name == "float":
        c.check(isinstance(value, (int, float)), f"{path}: a number")
    elif type_name in ("object", "datetime"):
        pass  # IntOrString and the like
    else:
        cls = getattr(kc, type_name)
        if not c.check(isinstance(value, dict), f"{path}: an object ({type_name})"):
            return
        by_json = {v: k for k, v in cls.attribute_map.items()}
        for k, v in value.items():
            if c.check(k in by_json, f"{path}: {type_name} has no field '{k}'"):
                check_type(v, cls.openapi_types[by_json[k]], f"{path}.{k}", k)


def check_keda(obj, where):
    spec = obj.get("spec", {})
    allowed = {"scaleTargetRef", "minReplicaCount", "maxReplicaCount", "pollingInterval", "cooldownPeriod",
               "idleReplicaCount", "initialCooldownPeriod", "advanced", "triggers", "fallback"}
    c.check(set(spec) <= allowed, f"{where}: ScaledObject spec fields {sorted(set(spec) - allowed)} are not KEDA's")
    c.check(obj["apiVersion"] == "keda.sh/v1alpha1", f"{where}: keda.sh/v1alpha1")
    c.check(isinstance(spec.get("scaleTargetRef", {}).get("name"), str), f"{where}: scaleTargetRef.name")
    hpa = spec.get("advanced", {}).get("horizontalPodAutoscalerConfig", {})
    if kc and "behavior" in hpa:
        check_type(hpa["behavior"], "V2HorizontalPodAutoscalerBehavior" if hasattr(kc, "V2HorizontalPodAutoscalerBehavior")
                   else "V2beta2HorizontalPodAutoscalerBehavior", f"{where}.spec.advanced.horizontalPodAutoscalerConfig.behavior", "")
    for i, t in enumerate(spec.get("triggers", [])):
        c.check(set(t) <= {"type", "metadata", "metricType", "name", "useCachedMetrics", "authenticationRef"},
                f"{where}: trigger {i} fields")
        c.check(all(isinstance(v, str) for v in t.get("metadata", {}).values()),
                f"{where}: trigger {i} metadata values are strings (KEDA's map[string]string)")


def validate(obj, where):
    api, kind = obj.get("apiVersion", ""), obj.get("kind", "")
    if not c.check(api and kind and obj.get("metadata", {}).get("name"), f"{where}: apiVersion, kind, metadata.name"):
        return
    if kind == "ScaledObject":
        return check_keda(obj, where)
    if kc is None:
        return
    cls_name = api.split("/")[-1].capitalize() + kind
    if not c.check(hasattr(kc, cls_name), f"{where}: {api} {kind} is a Kubernetes kind"):
        return
    check_type(obj, cls_name, f"{where}:{kind}/{obj['metadata']['name']}", "")
    try:
        api_client._ApiClient__deserialize(obj, cls_name)  # required fields
        c.check(True, "")
    except (ValueError, TypeError) as e:
        c.check(False, f"{where}: {kind}: {e}")


REQUIRE_TOOLS = os.environ.get("SYLVA_REQUIRE_TOOLS") == "1"
KUBECTL = os.environ.get("SYLVA_KUBECTL") or shutil.which("kubectl")
if not KUBECTL:
    c.check(not REQUIRE_TOOLS, "kubectl on PATH to render the kustomizations (deploy/packages-build.txt: kubernetes-client)")


def kubectl_minor():
    r = subprocess.run([KUBECTL, "version", "--client", "-o", "json"], capture_output=True, text=True)
    try:
        return int(re.match(r"\d+", json.loads(r.stdout)["clientVersion"]["minor"]).group(0))
    except (ValueError, KeyError, AttributeError):
        return 99


def legacy_copy(folder):
    """A copy of deploy/k8s for kubectl 1.20 (Debian 12's, kustomize v2.0): directories under
    `resources` become `bases`, path-only `patches` become `patchesStrategicMerge` — the same
    objects by the same rules, in the older spelling. Anything else that v2.0 lacks fails."""
    tmp = tempfile.mkdtemp(prefix="sylva-k8s-")
    shutil.copytree(K8S, os.path.join(tmp, "k8s"))
    for dirpath, _, files in os.walk(os.path.join(tmp, "k8s")):
        if "kustomization.yaml" not in files:
            continue
        kp = os.path.join(dirpath, "kustomization.yaml")
        with open(kp, encoding="utf-8") as f:
            k = yaml.safe_load(f)
        unknown = set(k) - {"apiVersion", "kind", "namespace", "resources", "patches", "configMapGenerator", "generatorOptions"}
        c.check(not unknown, f"{kp}: fields {sorted(unknown)} have no kubectl 1.20 spelling known to this check")
        dirs = [r for r in k.get("resources", []) if os.path.isdir(os.path.join(dirpath, r))]
        if dirs:
            k["resources"] = [r for r in k["resources"] if r not in dirs]
            k["bases"] = dirs
        if "patches" in k:
            c.check(all(set(p) == {"path"} for p in k["patches"]), f"{kp}: only path patches have a kubectl 1.20 spelling")
            k["patchesStrategicMerge"] = [p["path"] for p in k.pop("patches")]
        with open(kp, "w", encoding="utf-8") as f:
            yaml.safe_dump(k, f)
    return os.path.join(tmp, "k8s", os.path.relpath(folder, K8S))


def render(folder):
    """(objects, how): kubectl kustomize's output, else (no kubectl, not in CI) the folder's own resource files."""
    if KUBECTL:
        minor = kubectl_minor()
        src = legacy_copy(folder) if minor < 21 else folder
        how = f"kubectl 1.{minor} kustomize" + (" (the kubectl 1.20 spelling)" if minor < 21 else "")
        r = subprocess.run([KUBECTL, "kustomize", src], capture_output=True, text=True)
        if c.check(r.returncode == 0, f"{how} {folder}: {r.stderr.strip()}"):
            return [d for d in yaml.safe_load_all(r.stdout) if d], how
        return [], how
    return [d for _, d in manifests(folder)[1]], "resource files (no kubectl on PATH)"


def by_kind(objs, kind):
    return [o for o in objs if o.get("kind") == kind]


def container(pod, name):
    return next((x for x in pod["containers"] if x["name"] == name), None)


def env_value(cont, name):
    return next((e.get("value") for e in cont.get("env", []) if e["name"] == name), None)


def port_of(cont, name):
    return next((p["containerPort"] for p in cont.get("ports", []) if p.get("name") == name), None)


def nginx_directive(conf, name):
    return re.findall(rf"^\s*{name}\s+([^;{{]+);", conf, re.M)


def size_bytes(s):
    m = re.fullmatch(r"(\d+)([kKmM]?)", s.strip())
    return int(m.group(1)) * {"": 1, "k": 1024, "m": 1 << 20}[m.group(2).lower()] if m else -1


# --- every YAML file parses; every object is valid ----------------------------------------
for dirpath, _, files in os.walk(K8S):
    for f in sorted(files):
        if f.endswith(".yaml"):
            p = os.path.join(dirpath, f)
            try:
                with open(p, encoding="utf-8") as fh:
                    docs = [d for d in yaml.safe_load_all(fh) if d]
                c.check(docs, f"{p}: not empty")
            except yaml.YAMLError as e:
                c.check(False, f"{p}: {e}")

base_dir = os.path.join(K8S, "base")
kust, _ = manifests(base_dir)
objs, how = render(base_dir)
print(f"manifests: base rendered by {how}: {len(objs)} objects")
for o in objs:
    validate(o, "base")
c.check(not by_kind(objs, "HorizontalPodAutoscaler"), "no HorizontalPodAutoscaler beside the ScaledObject (KEDA makes it)")

deployments, services, scaled = by_kind(objs, "Deployment"), by_kind(objs, "Service"), by_kind(objs, "ScaledObject")
c.check(len(deployments) == 1 and len(services) == 1 and len(scaled) == 1, "one Deployment, one Service, one ScaledObject")
c.check(len(by_kind(objs, "PodDisruptionBudget")) == 1, "a PodDisruptionBudget")
dep, svc, so = deployments[0], services[0], scaled[0]
tpl = dep["spec"]["template"]
pod = tpl["spec"]
labels = tpl["metadata"]["labels"]


def selects(sel, what):
    c.check(sel and all(labels.get(k) == v for k, v in sel.items()), f"{what} selects the pods ({sel})")


selects(dep["spec"]["selector"]["matchLabels"], "the Deployment")
selects(svc["spec"]["selector"], "the Service")
for pdb in by_kind(objs, "PodDisruptionBudget"):
    selects(pdb["spec"]["selector"]["matchLabels"], "the PodDisruptionBudget")
for np_ in by_kind(objs, "NetworkPolicy"):
    selects(np_["spec"]["podSelector"]["matchLabels"], "the NetworkPolicy")
c.check("replicas" not in dep["spec"], "the Deployment leaves replicas to the autoscaler")

sylva, nginx = container(pod, "sylva"), container(pod, "nginx")
c.check(sylva and nginx, "containers sylva and nginx")
api_port = int(env_value(sylva, "SYLVA_PORT") or 8080)
metrics_port = int(env_value(sylva, "SYLVA_METRICS_PORT") or api_port)
c.check(port_of(sylva, "api") == api_port, f"sylva's port 'api' is SYLVA_PORT {api_port}")
c.check(port_of(sylva, "metrics") == metrics_port, f"sylva's port 'metrics' is SYLVA_METRICS_PORT {metrics_port}")
probes = {k: sylva.get(k, {}).get("httpGet", {}) for k in ("startupProbe", "livenessProbe", "readinessProbe")}
c.check(probes["livenessProbe"].get("path") == "/healthz", "liveness probes /healthz")
c.check(probes["startupProbe"].get("path") == "/healthz", "the startup probe probes /healthz")
c.check(probes["readinessProbe"].get("path") == "/readyz", "readiness probes /readyz")
for k, g in probes.items():
    c.check(g.get("path") in served, f"{k}: the server serves {g.get('path')}")
    c.check(g.get("port") in ("api", api_port), f"{k}: on Sylva's port ({g.get('port')})")
ann = tpl["metadata"].get("annotations", {})
c.check(ann.get("prometheus.io/scrape") == "true", "the pods are annotated for scraping")
c.check(ann.get("prometheus.io/port") == str(metrics_port), "the scrape port is the metrics port")
c.check(ann.get("prometheus.io/path") == "/metrics", "the scrape path is /metrics")
for p in svc["spec"]["ports"]:
    c.check(port_of(nginx, p["targetPort"]) is not None, f"the Service's targetPort {p['targetPort']} is an nginx port")
c.check(all(p["targetPort"] not in ("api", api_port) for p in svc["spec"]["ports"]), "the Service does not expose Sylva's own port")

# Shutdown: preStop sleeps, then SIGTERM drains; the grace period covers a queued render.
timeout = int(env_value(sylva, "SYLVA_REQUEST_TIMEOUT") or 60)
pre = sylva.get("lifecycle", {}).get("preStop", {}).get("exec", {}).get("command", [])
c.check(pre[:1] == ["sleep"], f"sylva's preStop sleeps while the endpoints drop the pod ({pre})")
sleep_s = int(pre[1]) if len(pre) == 2 and pre[1].isdigit() else 0
c.check(pod.get("terminationGracePeriodSeconds", 30) >= sleep_s + timeout + 10,
        "terminationGracePeriodSeconds covers the preStop sleep, --request-timeout and a render")
npre = " ".join(nginx.get("lifecycle", {}).get("preStop", {}).get("exec", {}).get("command", []))
c.check(f"sleep {sleep_s}" in npre and "nginx -s quit" in npre, "nginx's preStop waits as long, then quits gracefully")

# Security: unprivileged, read-only roots, writable volumes where things are written.
c.check(pod["securityContext"].get("runAsNonRoot") is True, "runAsNonRoot")
for cont in pod["containers"]:
    sc = cont.get("securityContext", {})
    c.check(sc.get("readOnlyRootFilesystem") is True, f"{cont['name']}: readOnlyRootFilesystem")
    c.check(sc.get("allowPrivilegeEscalation") is False, f"{cont['name']}: no privilege escalation")
    c.check("cpu" in cont.get("resources", {}).get("requests", {}) and cont["resources"].get("limits"),
            f"{cont['name']}: requests and limits")
volumes = {v["name"]: v for v in pod["volumes"]}
mounts = {m["mountPath"]: volumes.get(m["name"]) for m in sylva["volumeMounts"]}
c.check("emptyDir" in (mounts.get("/var/cache/sylva") or {}), "sylva's caches: an emptyDir at /var/cache/sylva")
nmounts = {m["mountPath"]: volumes.get(m["name"]) for m in nginx["volumeMounts"]}
c.check("emptyDir" in (nmounts.get("/tmp") or {}), "nginx writes to an emptyDir at /tmp")
conf_vol = nmounts.get("/etc/nginx/nginx.conf") or {}
gen = [g["name"] for g in kust.get("configMapGenerator", [])]
c.check(conf_vol.get("configMap", {}).get("name", "").startswith("sylva-nginx") and "sylva-nginx" in gen,
        "nginx.conf comes from the generated ConfigMap sylva-nginx")

# nginx.conf agrees with the pod.
conf = read("deploy/k8s/base/nginx.conf")
c.check(nginx_directive(conf, "listen") == [str(port_of(nginx, "http"))], "nginx listens on its container port 'http'")
c.check(nginx_directive(conf, "server") == [f"127.0.0.1:{api_port}"], f"nginx proxies to 127.0.0.1:{api_port} (SYLVA_PORT)")
max_body = int(env_value(sylva, "SYLVA_MAX_BODY") or 65536)
c.check([size_bytes(s) for s in nginx_directive(conf, "client_max_body_size")] == [max_body],
        f"nginx's client_max_body_size is SYLVA_MAX_BODY ({max_body})")
read_to = nginx_directive(conf, "proxy_read_timeout")
c.check(read_to and int(read_to[0].rstrip("s")) > timeout, "nginx waits longer than --request-timeout for a render")
for d in ("client_header_timeout", "client_body_timeout", "send_timeout", "large_client_header_buffers"):
    c.check(nginx_directive(conf, d), f"nginx sets {d}")
for d in ("pid", "client_body_temp_path", "proxy_temp_path"):
    c.check(all(v.startswith("/tmp/") for v in nginx_directive(conf, d)), f"nginx's {d} is under /tmp")
c.check(re.search(r"location = /metrics \{\s*return 404;", conf), "metrics are not served through the proxy")

# The autoscaler: one ScaledObject, CPU and queue depth, on the metric the server exports.
spec = so["spec"]
c.check(spec["scaleTargetRef"]["name"] == dep["metadata"]["name"] and spec["scaleTargetRef"].get("kind", "Deployment") == "Deployment",
        "the ScaledObject scales the Deployment")
types = [t["type"] for t in spec["triggers"]]
c.check(sorted(types) == ["cpu", "prometheus"], f"triggers cpu and prometheus ({types})")
for t in spec["triggers"]:
    md = t["metadata"]
    if t["type"] == "cpu":
        c.check(t.get("metricType") == "Utilization", "the cpu trigger is Utilization")
        cn = container(pod, md.get("containerName", ""))
        c.check(cn is not None and "cpu" in cn["resources"]["requests"], "the cpu trigger's containerName has a CPU request")
    if t["type"] == "prometheus":
        names = set(re.findall(r"sylva_[a-z_]+", md["query"]))
        c.check("sylva_render_queue_depth" in names, "the prometheus trigger reads sylva_render_queue_depth")
        c.check(names <= exported, f"the query's metrics {sorted(names - exported)} are exported by the server")
        c.check(f'namespace="{kust["namespace"]}"' in md["query"], "the query selects the kustomization's namespace")
        c.check(md.get("serverAddress", "").startswith("http"), "serverAddress")
        c.check(float(md.get("threshold", "0")) > 0, "threshold > 0")
for pdb in by_kind(objs, "PodDisruptionBudget"):
    mu = pdb["spec"].get("maxUnavailable")
    c.check(isinstance(mu, int) and mu < spec["minReplicaCount"], "the PDB leaves a replica serving at the minimum scale")


# --- overlays -------------------------------------------------------------------------------
def overlay(name):
    folder = os.path.join(K8S, "overlays", name)
    with open(os.path.join(folder, "kustomization.yaml"), encoding="utf-8") as f:
        k = yaml.safe_load(f)
    c.check(k.get("resources") == ["../../base"], f"overlay {name} builds on the base")
    base_names = {(o["kind"], o["metadata"]["name"]) for o in objs}
    for p in k.get("patches", []):
        with open(os.path.join(folder, p["path"]), encoding="utf-8") as f:
            patch = yaml.safe_load(f)
        c.check((patch["kind"], patch["metadata"]["name"]) in base_names, f"overlay {name}: {p['path']} patches a base object")
    rendered, how = render(folder)
    if KUBECTL:
        for o in rendered:
            validate(o, name)
        print(f"manifests: overlay {name} rendered by {how}: {len(rendered)} objects")
    else:
        print(f"manifests: overlay {name}: patch targets checked (no kubectl on PATH to render it)")
        rendered = []
    return folder, rendered


_, gpu = overlay("gpu")
if gpu:
    gpod = by_kind(gpu, "Deployment")[0]["spec"]["template"]["spec"]
    gs = container(gpod, "sylva")
    c.check(str(gs["resources"]["limits"].get("nvidia.com/gpu")) == "1", "gpu: one nvidia.com/gpu per pod")
    c.check(env_value(gs, "SYLVA_PORT") == str(api_port), "gpu: the base's environment is kept")
    c.check("graphics" in (env_value(gs, "NVIDIA_DRIVER_CAPABILITIES") or ""), "gpu: NVIDIA_DRIVER_CAPABILITIES has graphics")
    c.check(any(t.get("key") == "nvidia.com/gpu" for t in gpod.get("tolerations", [])), "gpu: tolerates the GPU taint")
    c.check(container(gpod, "nginx") is not None, "gpu: the proxy sidecar is kept")
    c.check(sorted(t["type"] for t in by_kind(gpu, "ScaledObject")[0]["spec"]["triggers"]) == ["cpu", "prometheus"],
            "gpu: the triggers are kept")

tls_dir, tls = overlay("tls")
tls_conf = read("deploy/k8s/overlays/tls/tls.conf")
c.check("include /etc/nginx/sylva.d/*.conf;" in conf, "nginx.conf includes /etc/nginx/sylva.d/*.conf (the TLS overlay)")
if tls:
    tpod = by_kind(tls, "Deployment")[0]["spec"]["template"]["spec"]
    tn = container(tpod, "nginx")
    tvol = {v["name"]: v for v in tpod["volumes"]}
    tm = {m["mountPath"]: tvol.get(m["name"]) for m in tn["volumeMounts"]}
    c.check(nginx_directive(tls_conf, "listen") == [f"{port_of(tn, 'https')} ssl"], "tls: nginx listens with TLS on port 'https'")
    c.check(port_of(tn, "http") is not None and "/tmp" in tm, "tls: the base's ports and mounts are kept")
    c.check("configMap" in (tm.get("/etc/nginx/sylva.d") or {}), "tls: tls.conf is mounted in /etc/nginx/sylva.d")
    certs = {os.path.dirname(v) for v in nginx_directive(tls_conf, "ssl_certificate") + nginx_directive(tls_conf, "ssl_certificate_key")}
    c.check(len(certs) == 1 and "secret" in (tm.get(certs.pop()) or {}), "tls: the certificate is the mounted Secret")
    ports = {p["name"]: p for p in by_kind(tls, "Service")[0]["spec"]["ports"]}
    c.check(ports.get("https", {}).get("targetPort") == "https" and "http" in ports, "tls: the Service has https and http")
c.done()
