# TLS at the nginx sidecar: HTTPS on port 443 of the Service (8443 in the pod), with the
# certificate of the kubernetes.io/tls Secret `sylva-tls` (tls.crt, tls.key), e.g.
#   kubectl -n sylva create secret tls sylva-tls --cert=fullchain.pem --key=privkey.pem
#   kubectl apply -k deploy/k8s/overlays/tls
# (Use it as a base of your own overlay to combine it with overlays/gpu.)
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - ../../base
generatorOptions:
  labels:
    app.kubernetes.io/part-of: sylva
configMapGenerator:
  - name: sylva-nginx-tls
    namespace: sylva
    files:
      - tls.conf
patches:
  - path: deployment-tls.yaml
  - path: service-tls.yaml
  - path: networkpolicy-tls.yaml
