# Sylva on Kubernetes: kubectl apply -k deploy/k8s/base (CPU nodes, lavapipe), or
# kubectl apply -k deploy/k8s/overlays/gpu (NVIDIA node pool). Needs KEDA (the
# ScaledObject) and a Prometheus that scrapes annotated pods; see README, "Deploy".
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: sylva
resources:
  - namespace.yaml
  - deployment.yaml
  - service.yaml
  - scaledobject.yaml
  - poddisruptionbudget.yaml
  - networkpolicy.yaml
# Every object carries app.kubernetes.io/part-of: sylva in its own metadata (the generated
# ConfigMaps through generatorOptions), in the syntax Debian 12's kubectl renders too.
generatorOptions:
  labels:
    app.kubernetes.io/part-of: sylva
configMapGenerator:
  - name: sylva-nginx
    files:
      - nginx.conf
