# One GPU per pod; the driver's Vulkan ICD comes from the container toolkit ("graphics"
# capability). If the cluster's NVIDIA runtime is not the default one, also set
# `runtimeClassName: nvidia` here.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: sylva
spec:
  template:
    spec:
      nodeSelector:
        nvidia.com/gpu.present: "true"
      tolerations:
        - key: nvidia.com/gpu
          operator: Exists
          effect: NoSchedule
      containers:
        - name: sylva
          env:
            - name: NVIDIA_DRIVER_CAPABILITIES
              value: graphics,compute,utility
          resources:
            requests:
              cpu: "2"
              memory: 2Gi
            limits:
              cpu: "4"
              memory: 4Gi
              nvidia.com/gpu: 1
