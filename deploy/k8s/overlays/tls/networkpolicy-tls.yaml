apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: sylva
spec:
  ingress:
    - ports:
        - port: http
          protocol: TCP
        - port: https
          protocol: TCP
        - port: metrics
          protocol: TCP
