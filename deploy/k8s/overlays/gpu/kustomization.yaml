# The GPU node pool: the same image on NVIDIA nodes (NVIDIA GPU operator or device plugin and
# container toolkit installed), one GPU per replica.
#   kubectl apply -k deploy/k8s/overlays/gpu
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - ../../base
patches:
  - path: deployment-gpu.yaml
  - path: scaledobject-gpu.yaml
