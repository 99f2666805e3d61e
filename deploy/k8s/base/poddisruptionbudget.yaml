# Node drains and upgrades take one replica at a time.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: sylva
  labels:
    app.kubernetes.io/part-of: sylva
spec:
  maxUnavailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: sylva
