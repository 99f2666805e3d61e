# Sylva on Kubernetes: kubectl apply -k deploy/k8s/base (CPU nodes, lavapipe), or
# kubectl apply -k deploy/k8s/overlays/gpu (NVIDIA node pool). Needs KEDA (the
# ScaledObject) and a Prometheus that scrapes annotated pods; see README, "Deploy".
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: sylva
labels:
  - pairs:
      app.kubernetes.io/part-of: sylva
resources:
  - namespace.yaml
  - deployment.yaml
  - service.yaml
  - scaledobject.yaml
  - poddisruptionbudget.yaml
  - networkpolicy.yaml
configMapGenerator:
  - name: sylva-nginx
    files:
      - nginx.conf
