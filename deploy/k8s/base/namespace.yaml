apiVersion: v1
kind: Namespace
metadata:
  name: sylva
  labels:
    app.kubernetes.io/part-of: sylva
