# GPUs are fewer and each renders many times faster than lavapipe: a smaller range.
apiVersion: keda.sh/v1alpha1
kind: ScaledObject
metadata:
  name: sylva
spec:
  minReplicaCount: 1
  maxReplicaCount: 8
